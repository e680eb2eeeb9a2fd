//! Archives the importer must refuse, each built here with the zip crate in a temporary folder;
//! every test asserts the exact error variant and that the message names the problem.

#![allow(clippy::unwrap_used)]

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};

use common::{controller_fmu, edited_controller, entries, entry_mut, write_zip};
use fmi_import::{Fmi2Error, Fmu, Limits, COSIMULATION_FUNCTIONS, MAX_ENTRIES};
use zip::write::SimpleFileOptions;

/// The controller's entries plus one more (name, bytes).
fn controller_plus(dir: &Path, file: &str, extra: (&str, &[u8])) -> PathBuf {
    edited_controller(dir, file, |list| {
        list.push((extra.0.to_owned(), extra.1.to_vec()));
    })
}

fn refusal(path: &Path) -> Fmi2Error {
    match Fmu::from_file(path) {
        Ok(_) => panic!("{} was accepted", path.display()),
        Err(e) => {
            eprintln!("{}: {e}", path.display());
            e
        }
    }
}

#[test]
fn zip_slip_entry() {
    let dir = tempfile::tempdir().unwrap();
    let path = controller_plus(dir.path(), "slip.fmu", ("../evil", b"x"));
    let err = refusal(&path);
    assert!(
        matches!(&err, Fmi2Error::EntryEscapes { entry } if entry == "../evil"),
        "{err:?}"
    );
    assert!(err.to_string().contains("\"../evil\""), "{err}");
    assert!(!dir.path().join("evil").exists());
    let path = controller_plus(dir.path(), "slip2.fmu", ("resources/../../evil", b"x"));
    assert!(matches!(refusal(&path), Fmi2Error::EntryEscapes { .. }));
}

#[test]
fn absolute_entry() {
    let dir = tempfile::tempdir().unwrap();
    let path = controller_plus(dir.path(), "abs.fmu", ("/tmp/fmi_import_evil", b"x"));
    let err = refusal(&path);
    assert!(
        matches!(&err, Fmi2Error::AbsoluteEntry { entry } if entry == "/tmp/fmi_import_evil"),
        "{err:?}"
    );
    assert!(err.to_string().contains("/tmp/fmi_import_evil"), "{err}");
}

#[test]
fn symlink_entry() {
    let dir = tempfile::tempdir().unwrap();
    let mut list = entries(&controller_fmu());
    list.retain(|(n, _)| !n.ends_with('/'));
    let path = dir.path().join("link.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let options = SimpleFileOptions::default();
    for (name, bytes) in &list {
        zip.start_file(name.as_str(), options).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.add_symlink("resources/passwd", "/etc/passwd", options)
        .unwrap();
    zip.finish().unwrap();
    let err = refusal(&path);
    assert!(
        matches!(&err, Fmi2Error::SymlinkEntry { entry } if entry == "resources/passwd"),
        "{err:?}"
    );
    assert!(err.to_string().contains("symbolic link"), "{err}");
}

#[test]
fn too_many_entries() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("many.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    for i in 0..=MAX_ENTRIES {
        zip.start_file(format!("resources/{i}.txt"), options)
            .unwrap();
    }
    zip.finish().unwrap();
    let err = refusal(&path);
    assert!(
        matches!(
            err,
            Fmi2Error::TooManyEntries { count, limit: MAX_ENTRIES } if count == MAX_ENTRIES + 1
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains(&MAX_ENTRIES.to_string()), "{err}");
}

#[test]
fn too_large_an_archive() {
    let limits = Limits {
        max_unpacked_bytes: 100_000,
        ..Limits::default()
    };
    // The controller FMU's binary alone is larger than 100 kB.
    let err = Fmu::from_file_with_limits(controller_fmu(), &limits).unwrap_err();
    assert!(
        matches!(err, Fmi2Error::ArchiveTooLarge { limit: 100_000, .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("100000 bytes"), "{err}");
    // And the default limit is ample for it.
    assert!(Fmu::from_file_with_limits(controller_fmu(), &Limits::default()).is_ok());
}

#[test]
fn missing_model_description() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_controller(dir.path(), "nomd.fmu", |list| {
        list.retain(|(n, _)| n != "modelDescription.xml");
    });
    let err = refusal(&path);
    assert!(
        matches!(&err, Fmi2Error::MissingModelDescription { archive } if archive == &path),
        "{err:?}"
    );
    assert!(err.to_string().contains("modelDescription.xml"), "{err}");
}

#[test]
fn missing_binary() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_controller(dir.path(), "nobin.fmu", |list| {
        list.retain(|(n, _)| !n.starts_with("binaries/"));
    });
    let err = refusal(&path);
    assert!(
        matches!(&err, Fmi2Error::MissingBinary { expected } if expected == "binaries/linux64/exo_controller.so"),
        "{err:?}"
    );
    assert!(
        err.to_string()
            .contains("binaries/linux64/exo_controller.so"),
        "{err}"
    );
}

#[test]
fn malformed_xml() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_controller(dir.path(), "badxml.fmu", |list| {
        let md = entry_mut(list, "modelDescription.xml");
        let text = String::from_utf8(md.clone()).unwrap();
        // Cut inside ModelVariables: unclosed elements.
        let cut = text.find("<ModelStructure>").unwrap();
        *md = text.as_bytes()[..cut].to_vec();
    });
    let err = refusal(&path);
    assert!(
        matches!(&err, Fmi2Error::MalformedXml { file, .. } if file.ends_with("modelDescription.xml")),
        "{err:?}"
    );
    assert!(err.to_string().contains("malformed XML"), "{err}");

    // Well-formed but wrong where it matters: the error names the variable and the attribute.
    let path = edited_controller(dir.path(), "badattr.fmu", |list| {
        let md = entry_mut(list, "modelDescription.xml");
        let text = String::from_utf8(md.clone()).unwrap().replacen(
            r#"name="q[2]" valueReference="1""#,
            r#"name="q[2]" valueReference="one""#,
            1,
        );
        *md = text.into_bytes();
    });
    let err = refusal(&path);
    assert!(
        matches!(&err, Fmi2Error::InvalidAttribute { element, attribute: "valueReference", value, .. }
            if element == "ScalarVariable \"q[2]\"" && value == "one"),
        "{err:?}"
    );
}

#[test]
fn missing_symbols_are_all_listed() {
    let libm = Path::new("/lib/x86_64-linux-gnu/libm.so.6");
    assert!(
        libm.is_file(),
        "the test uses {} as a non-FMU library",
        libm.display()
    );
    let dir = tempfile::tempdir().unwrap();
    let path = edited_controller(dir.path(), "libm.fmu", |list| {
        *entry_mut(list, "binaries/linux64/exo_controller.so") = std::fs::read(libm).unwrap();
    });
    let err = refusal(&path);
    match &err {
        Fmi2Error::MissingSymbols { library, missing } => {
            assert!(library.ends_with("binaries/linux64/exo_controller.so"));
            assert_eq!(missing.as_slice(), COSIMULATION_FUNCTIONS.as_slice());
        }
        other => panic!("expected MissingSymbols, got {other:?}"),
    }
    let message = err.to_string();
    assert!(message.contains("lacks 34 of the 34"), "{message}");
    for name in ["fmi2Instantiate", "fmi2DoStep", "fmi2GetStringStatus"] {
        assert!(message.contains(name), "{message}");
    }
}

#[test]
fn a_wrong_guid_fails_instantiation() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited_controller(dir.path(), "guid.fmu", |list| {
        let md = entry_mut(list, "modelDescription.xml");
        let text = String::from_utf8(md.clone()).unwrap();
        let start = text.find("guid=\"{").unwrap() + 7;
        // Flip one hex digit of the GUID.
        let mut bytes = text.into_bytes();
        bytes[start] = if bytes[start] == b'0' { b'1' } else { b'0' };
        *md = bytes;
    });
    let fmu = Fmu::from_file(&path).unwrap();
    let err = fmu.instantiate("guid").unwrap_err();
    assert!(
        matches!(&err, Fmi2Error::InstantiationFailed { instance_name, last_message: Some(m) }
            if instance_name == "guid" && m.contains("wrong GUID")),
        "{err:?}"
    );
    assert!(
        err.to_string().contains("fmi2Instantiate returned NULL"),
        "{err}"
    );
}

#[test]
fn a_plain_copy_is_accepted() {
    // The rewriting helpers themselves do not break the FMU.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("copy.fmu");
    write_zip(&path, &entries(&controller_fmu()));
    let fmu = Fmu::from_file(&path).unwrap();
    assert!(fmu.resource_uri().starts_with("file:///"));
    assert!(fmu.resource_uri().ends_with("/resources"));
    let folder = fmu.unpacked_folder().to_owned();
    assert!(folder.join("modelDescription.xml").is_file());
    drop(fmu);
    assert!(
        !folder.exists(),
        "the unpacked folder is deleted with the last user"
    );
}
