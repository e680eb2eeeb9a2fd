//! The importer under hostile input: the modelDescription parser and the unpacking path fed
//! mutated and random bytes (seeded, `rand_pcg`), zip bombs, zip-slip and absolute entry names,
//! symbolic links, deep nesting and oversized descriptions. Each must be a clear error (an
//! `Fmi2Error` variant naming the rule), never a panic, and nothing may be written outside the
//! extraction folder: this test binary points `TMPDIR` at `<base>/tmp` and checks that `<base>`
//! holds nothing else and that `<base>/tmp` is empty after each archive.

#![allow(clippy::unwrap_used)]

use std::io::Write;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

use fmi_import::{Fmi2Error, Fmu, Limits, ModelDescription, MAX_XML_DEPTH};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use zip::write::SimpleFileOptions;

/// `<base>`: `TMPDIR` is `<base>/tmp` for this whole test binary; archives go to `<base>/in`.
fn base() -> &'static Path {
    static BASE: OnceLock<PathBuf> = OnceLock::new();
    BASE.get_or_init(|| {
        let base = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fmi_import-fuzz");
        let _ = std::fs::remove_dir_all(&base);
        std::fs::create_dir_all(base.join("tmp")).unwrap();
        std::fs::create_dir_all(base.join("in")).unwrap();
        // Set once, before any test unpacks anything (all go through `base()` first).
        std::env::set_var("TMPDIR", base.join("tmp"));
        base
    })
}

/// Serializes the tests (they share `<base>`) and checks the folders after `body`.
fn contained<T>(body: impl FnOnce(&Path) -> T) -> T {
    static LOCK: Mutex<()> = Mutex::new(());
    let _guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let base = base();
    let out = body(&base.join("in"));
    let mut outside: Vec<_> = std::fs::read_dir(base)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    outside.sort();
    assert_eq!(
        outside,
        ["in", "tmp"],
        "something was written next to the extraction folder"
    );
    let left: Vec<_> = std::fs::read_dir(base.join("tmp")).unwrap().collect();
    assert!(
        left.is_empty(),
        "the extraction folder was not removed: {left:?}"
    );
    out
}

fn golden_xml() -> Vec<u8> {
    std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fmu/exo_controller/modelDescription.xml"
    ))
    .unwrap()
}

/// A small archive: the controller's description, a "binary" that is not one, a resource.
fn archive(entries: &[(&str, &[u8])]) -> Vec<u8> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default();
    for (name, bytes) in entries {
        zip.start_file(*name, options).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap().into_inner()
}

fn small_fmu() -> Vec<u8> {
    let md = golden_xml();
    archive(&[
        ("modelDescription.xml", &md),
        ("binaries/linux64/exo_controller.so", b"not an ELF file"),
        ("resources/a.txt", b"a resource"),
    ])
}

/// Imports `bytes` as a `.fmu`; a panic fails the test with `what`.
fn import(dir: &Path, bytes: &[u8], limits: &Limits, what: &str) -> Result<Fmu, Fmi2Error> {
    let path = dir.join("case.fmu");
    std::fs::write(&path, bytes).unwrap();
    let result = catch_unwind(AssertUnwindSafe(|| {
        Fmu::from_file_with_limits(&path, limits)
    }));
    std::fs::remove_file(&path).unwrap();
    result.unwrap_or_else(|_| panic!("the importer panicked on {what}"))
}

const SNIPPETS: [&str; 18] = [
    "<",
    ">",
    "\"",
    "&amp;",
    "&#xFFFFFFFF;",
    "&#0;",
    "<![CDATA[",
    "<!--",
    "<?xml version=\"1.0\"?>",
    "<!DOCTYPE x [<!ENTITY a \"aaaaaaaaaa\">]>",
    "&a;",
    "</fmiModelDescription>",
    "valueReference=\"-1\"",
    "valueReference=\"99999999999999\"",
    "causality=\"bogus\"",
    "\0",
    "\u{FEFF}",
    "<ScalarVariable name=\"x\" valueReference=\"0\"><Real/><Integer/></ScalarVariable>",
];

/// One random edit of `bytes`.
fn mutate(rng: &mut Pcg64Mcg, bytes: &mut Vec<u8>) {
    let n = bytes.len().max(1);
    match rng.random_range(0..7) {
        0 => {
            let i = rng.random_range(0..n);
            if let Some(b) = bytes.get_mut(i) {
                *b ^= 1 << rng.random_range(0..8);
            }
        }
        1 => {
            let i = rng.random_range(0..n);
            let j = (i + rng.random_range(1..200)).min(bytes.len());
            bytes.drain(i.min(bytes.len())..j);
        }
        2 => {
            let i = rng.random_range(0..n).min(bytes.len());
            let j = (i + rng.random_range(1..300)).min(bytes.len());
            let copy = bytes[i..j].to_vec();
            bytes.splice(i..i, copy);
        }
        3 => {
            let i = rng.random_range(0..n).min(bytes.len());
            let s = SNIPPETS[rng.random_range(0..SNIPPETS.len())];
            bytes.splice(i..i, s.bytes());
        }
        4 => bytes.truncate(rng.random_range(0..n)),
        5 => {
            let i = rng.random_range(0..n).min(bytes.len());
            let garbage: Vec<u8> = (0..rng.random_range(1..64)).map(|_| rng.random()).collect();
            bytes.splice(i..i, garbage);
        }
        _ => {
            *bytes = (0..rng.random_range(0..2000))
                .map(|_| rng.random())
                .collect()
        }
    }
}

#[test]
fn the_parser_survives_mutated_and_random_descriptions() {
    let golden = golden_xml();
    assert!(ModelDescription::parse(std::str::from_utf8(&golden).unwrap()).is_ok());
    let mut rng = Pcg64Mcg::seed_from_u64(9);
    let (mut accepted, mut refused) = (0, 0);
    for k in 0..4000 {
        let mut bytes = golden.clone();
        for _ in 0..rng.random_range(1..4) {
            mutate(&mut rng, &mut bytes);
        }
        let text = String::from_utf8_lossy(&bytes);
        let result = catch_unwind(|| ModelDescription::parse(&text))
            .unwrap_or_else(|_| panic!("the parser panicked on mutant {k} (seed 9)"));
        match result {
            Ok(_) => accepted += 1,
            Err(e) => {
                assert!(!e.to_string().is_empty());
                refused += 1;
            }
        }
    }
    eprintln!("4000 mutated descriptions: {accepted} accepted, {refused} refused");
    assert!(
        refused > 2000,
        "only {refused} refused: the mutations are too weak"
    );
}

#[test]
fn descriptions_read_from_files_refuse_bad_encodings_and_sizes() {
    contained(|dir| {
        let path = dir.join("modelDescription.xml");
        let mut bytes = golden_xml();
        bytes[200] = 0xFF;
        std::fs::write(&path, &bytes).unwrap();
        let err = ModelDescription::from_file(&path).unwrap_err();
        assert!(
            matches!(err, Fmi2Error::NotUtf8 { offset: 200, .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("not UTF-8"), "{err}");
        std::fs::write(&path, golden_xml()).unwrap();
        let err = ModelDescription::from_file_with_limit(&path, 1000).unwrap_err();
        assert!(
            matches!(err, Fmi2Error::ModelDescriptionTooLarge { limit: 1000, .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("limit of 1000 bytes"), "{err}");
        std::fs::remove_file(&path).unwrap();
    });
}

#[test]
fn deep_nesting_is_refused_by_the_depth_limit() {
    let golden = String::from_utf8(golden_xml()).unwrap();
    let nested = |depth: usize| {
        let tool = format!(
            "<VendorAnnotations><Tool name=\"fuzz\">{}{}</Tool></VendorAnnotations>",
            "<a>".repeat(depth),
            "</a>".repeat(depth)
        );
        golden.replacen("<ModelVariables>", &format!("{tool}<ModelVariables>"), 1)
    };
    // fmiModelDescription, VendorAnnotations, Tool: 3 levels before the nest.
    assert!(ModelDescription::parse(&nested(MAX_XML_DEPTH - 3)).is_ok());
    for depth in [MAX_XML_DEPTH - 2, 1_000_000] {
        let err = ModelDescription::parse(&nested(depth)).unwrap_err();
        assert!(
            matches!(
                err,
                Fmi2Error::XmlTooDeep {
                    limit: MAX_XML_DEPTH,
                    ..
                }
            ),
            "{err:?}"
        );
        assert!(
            err.to_string()
                .contains(&format!("limit of {MAX_XML_DEPTH} levels")),
            "{err}"
        );
    }
}

#[test]
fn unpacking_survives_mutated_and_random_archives() {
    let good = small_fmu();
    contained(|dir| {
        // The unmutated archive unpacks and fails only at loading its non-binary.
        let err = import(dir, &good, &Limits::default(), "the unmutated archive").unwrap_err();
        assert!(matches!(err, Fmi2Error::LoadLibrary { .. }), "{err:?}");
    });
    let mut rng = Pcg64Mcg::seed_from_u64(10);
    let mut kinds = std::collections::BTreeMap::<String, usize>::new();
    for k in 0..1500 {
        let mut bytes = good.clone();
        for _ in 0..rng.random_range(1..3) {
            mutate(&mut rng, &mut bytes);
        }
        let err = contained(|dir| {
            import(
                dir,
                &bytes,
                &Limits::default(),
                &format!("mutant {k} (seed 10)"),
            )
        });
        let err = err
            .err()
            .unwrap_or_else(|| panic!("mutant {k} was accepted"));
        let text = format!("{err:?}");
        let kind = text.split([' ', '{', '(']).next().unwrap_or("").to_owned();
        *kinds.entry(kind).or_default() += 1;
    }
    eprintln!("1500 mutated archives, errors by kind: {kinds:?}");
    assert!(kinds.len() >= 3, "{kinds:?}");
}

/// Patches every local and central header's uncompressed size of an archive to `declared`.
fn declare_size(bytes: &mut [u8], declared: u32) {
    for i in 0..bytes.len().saturating_sub(30) {
        match &bytes[i..i + 4] {
            b"PK\x03\x04" => bytes[i + 22..i + 26].copy_from_slice(&declared.to_le_bytes()),
            b"PK\x01\x02" => bytes[i + 24..i + 28].copy_from_slice(&declared.to_le_bytes()),
            _ => {}
        }
    }
}

#[test]
fn zip_bombs_stop_at_the_limits() {
    let zeros = vec![0u8; 8 << 20];
    // A lying header: 8 MiB of zeros (8 kB deflated) declared as 100 bytes.
    let mut lying = archive(&[("resources/zeros.bin", &zeros)]);
    assert!(lying.len() < 100_000);
    declare_size(&mut lying, 100);
    let err =
        contained(|dir| import(dir, &lying, &Limits::default(), "a lying header")).unwrap_err();
    assert!(
        matches!(&err, Fmi2Error::EntryLargerThanDeclared { entry, declared: 100 } if entry == "resources/zeros.bin"),
        "{err:?}"
    );
    assert!(
        err.to_string()
            .contains("more than the 100 bytes its header declares"),
        "{err}"
    );

    // A huge declared size (4 GiB) is refused before anything is written.
    let mut huge = archive(&[("resources/zeros.bin", b"0")]);
    declare_size(&mut huge, 0xFFFF_FFF0);
    let err = contained(|dir| import(dir, &huge, &Limits::default(), "a huge declared size"))
        .unwrap_err();
    assert!(
        matches!(
            err,
            Fmi2Error::ArchiveTooLarge {
                limit: fmi_import::MAX_UNPACKED_BYTES,
                ..
            }
        ),
        "{err:?}"
    );

    // Honest entries that add up past the limit.
    let limits = Limits {
        max_unpacked_bytes: 1 << 20,
        ..Limits::default()
    };
    let half = vec![0u8; 600_000];
    let honest = archive(&[("resources/a.bin", &half), ("resources/b.bin", &half)]);
    let err = contained(|dir| import(dir, &honest, &limits, "two large entries")).unwrap_err();
    assert!(
        matches!(
            err,
            Fmi2Error::ArchiveTooLarge {
                limit: 1_048_576,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("limit of 1048576 bytes"), "{err}");

    // A description over its own limit.
    let limits = Limits {
        max_model_description_bytes: 1000,
        ..Limits::default()
    };
    let err =
        contained(|dir| import(dir, &small_fmu(), &limits, "a large description")).unwrap_err();
    assert!(
        matches!(err, Fmi2Error::ModelDescriptionTooLarge { limit: 1000, .. }),
        "{err:?}"
    );
    assert!(
        err.to_string().contains("case.fmu/modelDescription.xml"),
        "{err}"
    );
}

#[test]
fn escaping_absolute_and_link_entries_are_refused_and_write_nothing() {
    let md = golden_xml();
    for (name, want) in [
        ("../x", "EntryEscapes"),
        ("../../x", "EntryEscapes"),
        ("resources/../../x", "EntryEscapes"),
        ("./../x", "EntryEscapes"),
        ("a\\..\\..\\x", "EntryEscapes"),
        ("../tmp/x", "EntryEscapes"),
        ("/tmp/fmi_import_fuzz_abs", "AbsoluteEntry"),
        ("\\\\server\\share\\x", "AbsoluteEntry"),
        ("C:/x", "AbsoluteEntry"),
        ("C:\\x", "AbsoluteEntry"),
        ("resources/c:x", "InvalidEntryName"),
    ] {
        let bytes = archive(&[("modelDescription.xml", &md), (name, b"x")]);
        let err = contained(|dir| import(dir, &bytes, &Limits::default(), name)).unwrap_err();
        let text = format!("{err:?}");
        assert!(text.starts_with(want), "{name}: {text}");
        assert!(
            err.to_string().contains(&format!("{name:?}")),
            "{name}: {err}"
        );
    }
    assert!(!Path::new("/tmp/fmi_import_fuzz_abs").exists());

    // A symbolic link, to a file outside and to a folder inside.
    for target in ["/etc/passwd", "../.."] {
        let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
        let options = SimpleFileOptions::default();
        zip.start_file("modelDescription.xml", options).unwrap();
        zip.write_all(&md).unwrap();
        zip.add_symlink("resources/link", target, options).unwrap();
        let bytes = zip.finish().unwrap().into_inner();
        let err = contained(|dir| import(dir, &bytes, &Limits::default(), target)).unwrap_err();
        assert!(
            matches!(&err, Fmi2Error::SymlinkEntry { entry } if entry == "resources/link"),
            "{err:?}"
        );
    }
}
