//! What the arm FMUs' tests (`arm_fmu.rs`, `arm_plant_fmu.rs`) share: the repository's folders,
//! the example scenarios, the arm controller FMU of either version in the loop.

use std::path::{Path, PathBuf};

use cosim_master::FmuController;
use exo_sim::Scenario;
use fmi_import::fmi3::Fmu3;

/// The repository's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The example scenario of `arm`, shortened to `duration_s` (the FMUs' start values come from the
/// full file; the duration is not one of them).
pub fn scenario<const N: usize>(arm: &str, duration_s: f64) -> Scenario<N> {
    let path = root().join(format!("models/scenarios/own-arm-{arm}.toml"));
    let mut table: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    table.insert("duration_s".into(), toml::Value::Float(duration_s));
    Scenario::<N>::parse_table(table).unwrap()
}

/// Which archive of an arm FMU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Version {
    /// `NAME-ARM.fmu`.
    Fmi2,
    /// `NAME-ARM-fmi3.fmu`.
    Fmi3,
}

/// `target/fmu/NAME-ARM.fmu` (`NAME-ARM-fmi3.fmu`), e.g. `exo_arm_plant-panda-fmi3.fmu`.
pub fn archive(name: &str, arm: &str, version: Version) -> PathBuf {
    let suffix = match version {
        Version::Fmi2 => "",
        Version::Fmi3 => "-fmi3",
    };
    let path = root().join(format!("target/fmu/{name}-{arm}{suffix}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: build it with `bash fmu/{name}/build.sh` (the test command does)",
        path.display()
    );
    path
}

/// Instantiates the archive `name`-`arm` of `version` after `tamper` has changed its unpacked
/// `resources/`; the error.
pub fn refused_in(name: &str, arm: &str, version: Version, tamper: impl FnOnce(&Path)) -> String {
    let path = archive(name, arm, version);
    let result = match version {
        Version::Fmi2 => {
            let fmu = fmi_import::Fmu::from_file(&path).unwrap();
            tamper(&fmu.unpacked_folder().join("resources"));
            fmu.instantiate("tampered").map(drop)
        }
        Version::Fmi3 => {
            let fmu = Fmu3::from_file(&path).unwrap();
            tamper(&fmu.unpacked_folder().join("resources"));
            fmu.instantiate("tampered").map(drop)
        }
    };
    match result {
        Ok(()) => panic!("{name}-{arm} ({version:?}): the tampered FMU was instantiated"),
        Err(e) => e.to_string(),
    }
}

/// [`refused_in`] both versions: the two errors (the same rule, each version's message).
pub fn refused(name: &str, arm: &str, tamper: impl Fn(&Path)) -> [String; 2] {
    [Version::Fmi2, Version::Fmi3].map(|v| refused_in(name, arm, v, &tamper))
}

/// The arm controller FMU `exo_arm_controller-ARM` of `version` in the loop: FMI 2.0 with the
/// scenario's controller as parameters, FMI 3.0 with the start values `exofmu fmu arm` took from
/// the same scenario file.
pub fn controller<const N: usize>(
    arm: &str,
    sc: &Scenario<N>,
    version: Version,
) -> FmuController<N> {
    let path = archive("exo_arm_controller", arm, version);
    match version {
        Version::Fmi2 => {
            FmuController::for_arm_scenario(&fmi_import::Fmu::from_file(path).unwrap(), sc)
        }
        Version::Fmi3 => {
            FmuController::for_fmi3_arm_archive(&Fmu3::from_file(path).unwrap(), sc.duration_s)
        }
    }
    .unwrap()
}
