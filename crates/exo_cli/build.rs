//! Builds the controller FMU that `exofmu` carries inside itself (`include_bytes!` in
//! `src/fmu_embed.rs`), so that the installed binary runs its FMU-in-the-loop rows without the
//! repository.
//!
//! A nested `cargo build --release --locked -p exo_controller` in a target folder of its own (the
//! outer build holds the lock of its own folder), with the profile of the workspace, debug info
//! stripped; then the crate's packager `package-exo-controller` writes `OUT_DIR/exo_controller.fmu`
//! exactly as `bash fmu/exo_controller/build.sh` does. The nested folder is kept beside the outer
//! build's profile folder (`<target>/<profile>/embedded-fmu`), so clippy, doc and test reuse it and
//! only a change of the controller's sources rebuilds it.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Variables of the outer build that must not reach the nested cargo: its output folders and
/// wrappers (clippy's driver), and what cargo sets for this script only.
fn scrubbed(name: &str) -> bool {
    const EXACT: &[&str] = &[
        "CARGO_TARGET_DIR",
        "CARGO_BUILD_TARGET_DIR",
        "CARGO_BUILD_TARGET",
        "RUSTC_WORKSPACE_WRAPPER",
        "CARGO_PRIMARY_PACKAGE",
        "CARGO_CRATE_NAME",
        "OUT_DIR",
        "TARGET",
        "HOST",
        "NUM_JOBS",
        "OPT_LEVEL",
        "DEBUG",
        "PROFILE",
        "RUSTDOC",
    ];
    const PREFIXES: &[&str] = &[
        "CARGO_PKG_",
        "CARGO_CFG_",
        "CARGO_FEATURE_",
        "CARGO_MANIFEST_",
    ];
    EXACT.contains(&name) || PREFIXES.iter().any(|p| name.starts_with(p))
}

fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| panic!("cargo sets {name} for build scripts"))
}

fn main() {
    let manifest_dir = PathBuf::from(env("CARGO_MANIFEST_DIR"));
    let workspace = manifest_dir
        .parent()
        .and_then(Path::parent)
        .expect("crates/exo_cli lies two folders below the workspace root")
        .to_owned();
    let out_dir = PathBuf::from(env("OUT_DIR"));
    // OUT_DIR = <target>/[<triple>/]<profile>/build/exo_cli-<hash>/out
    let profile_dir = out_dir
        .ancestors()
        .nth(3)
        .expect("OUT_DIR has the layout <profile>/build/<pkg>/out")
        .to_owned();
    let nested_target = profile_dir.join("embedded-fmu");
    for watched in [
        "Cargo.toml",
        "Cargo.lock",
        "fmu/exo_controller",
        "fmu/exo_controller_core",
        "crates/exo_model",
        "crates/exo_control",
        "crates/fmi_export",
        "crates/fmi_ffi",
    ] {
        println!(
            "cargo:rerun-if-changed={}",
            workspace.join(watched).display()
        );
    }
    println!("cargo:rerun-if-changed=build.rs");

    let cargo = env("CARGO");
    let mut build = Command::new(&cargo);
    build
        .args(["build", "--release", "--locked", "-p", "exo_controller"])
        .args(["--lib", "--bin", "package-exo-controller"])
        .arg("--manifest-path")
        .arg(workspace.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&nested_target)
        // The binary goes into the FMU without debug info, as fmu/build.sh strips it (cargo passes
        // `strip` on only when the profile makes no debug info; debug info does not change code).
        .env("CARGO_PROFILE_RELEASE_DEBUG", "false")
        .env("CARGO_PROFILE_RELEASE_STRIP", "debuginfo");
    for (name, _) in std::env::vars_os() {
        if let Some(name) = name.to_str().filter(|n| scrubbed(n)) {
            build.env_remove(name);
        }
    }
    let status = build
        .status()
        .unwrap_or_else(|e| panic!("cannot start {cargo}: {e}"));
    assert!(
        status.success(),
        "the nested build of the controller FMU failed ({status}): {build:?}"
    );
    let release = nested_target.join("release");
    let library = release.join(format!(
        "{}exo_controller{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    let packager = release.join(format!(
        "package-exo-controller{}",
        std::env::consts::EXE_SUFFIX
    ));
    // The library goes into the platform folder of the triple it was built for (the host's: the
    // nested build takes no --target), as `bash fmu/build.sh` packs it.
    let status = Command::new(&packager)
        .arg(&out_dir)
        .arg(format!("{}={}", env("HOST"), library.display()))
        .status()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", packager.display()));
    assert!(status.success(), "{} failed ({status})", packager.display());
}
