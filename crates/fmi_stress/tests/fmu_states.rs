//! Serialized FMU states: bit-exact across processes for each FMU, and every foreign or damaged
//! blob refused with a message naming the problem.

use std::process::Command;

use fmi_import::Fmu;
use fmi_stress::{built_fmu, states, FMU_NAMES};

fn open(name: &str) -> Fmu {
    Fmu::from_file(built_fmu(name))
        .unwrap_or_else(|e| panic!("{e} (build it with `bash fmu/{name}/build.sh`)"))
}

fn state_blob(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_state-blob"))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("state-blob: {e}"));
    assert!(
        out.status.success(),
        "state-blob {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_state_saved_in_one_process_restores_bit_for_bit_in_another() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    for name in FMU_NAMES {
        let path = |f: &str| dir.path().join(format!("{name}-{f}")).display().to_string();
        let (blob, saved, restored) = (path("state.bin"), path("saved.bin"), path("restored.bin"));
        state_blob(&["save", name, &blob, &saved]);
        state_blob(&["restore", name, &blob, &restored]);
        let read = |p: &str| std::fs::read(p).unwrap_or_else(|e| panic!("{p}: {e}"));
        let (a, b) = (read(&saved), read(&restored));
        assert!(
            !a.is_empty() && a.len() % 8 == 0,
            "{name}: trace of {} bytes",
            a.len()
        );
        assert!(a == b, "{name}: the restored run differs from the original");
        // And in this process too, the same bits.
        let fmu = open(name);
        let (blob_here, trace) = states::save(&fmu).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            blob_here,
            read(&blob),
            "{name}: blobs differ between processes"
        );
        assert_eq!(states::trace_bytes(&trace), a);
    }
}

/// The FMU's refusal of `blob` as text (the importer's error carries the FMU's log line).
fn refusal(fmu: &Fmu, blob: &[u8]) -> String {
    let mut i = states::start(fmu, "target").unwrap_or_else(|e| panic!("{e}"));
    match i.deserialize_fmu_state(blob) {
        Ok(_) => panic!("a bad blob was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn foreign_and_damaged_blobs_are_refused_by_name() {
    let controller = open("exo_controller");
    let plant = open("exo_plant_paper");
    let (controller_blob, _) = states::save(&controller).unwrap_or_else(|e| panic!("{e}"));
    let (plant_blob, _) = states::save(&plant).unwrap_or_else(|e| panic!("{e}"));

    let e = refusal(&plant, &controller_blob);
    assert!(
        e.contains("state of model `exo_controller`, this is `exo_plant_paper`"),
        "{e}"
    );
    let e = refusal(&controller, &plant_blob);
    assert!(
        e.contains("state of model `exo_plant_paper`, this is `exo_controller`"),
        "{e}"
    );

    // Another format version (bytes 8..12, after the magic).
    let mut old = controller_blob.clone();
    old[8..12].copy_from_slice(&1u32.to_le_bytes());
    let e = refusal(&controller, &old);
    assert!(
        e.contains("state format version 1, this FMU reads version 2"),
        "{e}"
    );

    // Another build: one character of the GUID changed.
    let guid = controller.description().guid.clone();
    let at = controller_blob
        .windows(guid.len())
        .position(|w| w == guid.as_bytes())
        .unwrap_or_else(|| panic!("no GUID in the blob"));
    let mut other_build = controller_blob.clone();
    let c = &mut other_build[at + 1];
    *c = if *c == b'0' { b'1' } else { b'0' };
    let e = refusal(&controller, &other_build);
    assert!(e.contains("state of build"), "{e}");

    let e = refusal(&controller, &controller_blob[..controller_blob.len() - 7]);
    assert!(e.contains("truncated"), "{e}");
    let e = refusal(&controller, &controller_blob[..20]);
    assert!(e.contains("truncated"), "{e}");
    let e = refusal(&controller, &[]);
    assert!(e.contains("truncated"), "{e}");

    let mut longer = controller_blob.clone();
    longer.push(0);
    let e = refusal(&controller, &longer);
    assert!(e.contains("1 trailing bytes"), "{e}");

    // A flipped bit anywhere in the payload or the checksum.
    for at in [
        controller_blob.len() / 2,
        controller_blob.len() - 40,
        controller_blob.len() - 1,
    ] {
        let mut flipped = controller_blob.clone();
        flipped[at] ^= 0x08;
        let e = refusal(&controller, &flipped);
        assert!(
            e.contains("corrupted") && e.contains("SHA-256"),
            "byte {at}: {e}"
        );
    }

    let e = refusal(&controller, b"not a state at all, just text");
    assert!(e.contains("bad magic number"), "{e}");
}
