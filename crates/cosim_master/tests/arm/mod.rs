//! What the arm FMUs' tests (`arm_fmu.rs`, `arm_plant_fmu.rs`) share: the repository's folders,
//! the example scenarios, and the FMI 3.0 arm controller as a [`SampledController`].

use std::path::{Path, PathBuf};

use exo_control::ReferenceSample;
use exo_model::{ArmStateN, JointVectorN};
use exo_sim::{ControllerOutput, SampledController, Scenario, SimError, TorqueTerms};
use fmi_import::fmi3::{Fmu3, Instance3};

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

/// An error of an FMU in the loop as the loop's error at `time_s`.
pub fn external(time_s: f64, e: &fmi_import::Fmi2Error) -> SimError {
    SimError::External {
        time_s,
        message: e.to_string(),
    }
}

/// The FMI 3.0 arm controller as a [`SampledController`]: each period the five input arrays set
/// in one `fmi3SetFloat64`, the six output arrays read in one `fmi3GetFloat64`, then
/// `fmi3DoStep` (the order of `FmuController`). Its parameters are the archive's start values,
/// which `exofmu fmu arm` took from the same scenario file.
pub struct Fmu3Controller<const N: usize> {
    instance: Instance3,
    /// q, qd, q_ref, qd_ref, qdd_ref.
    inputs: [u32; 5],
    /// tau, v_o, s, s_o, e1, e2.
    outputs: [u32; 6],
}

impl<const N: usize> Fmu3Controller<N> {
    /// Instantiated with the archive's start values and initialized at t = 0 (stop `duration_s`).
    pub fn new(fmu: &Fmu3, duration_s: f64) -> Self {
        let md = fmu.description();
        let vr = |name: &str| {
            let v = md.variable(name).unwrap();
            assert_eq!(v.dimensions.len(), 1, "{name} is an array of one dimension");
            v.value_reference
        };
        let inputs = ["q", "qd", "q_ref", "qd_ref", "qdd_ref"].map(vr);
        let outputs = ["tau", "v_o", "s", "s_o", "e1", "e2"].map(vr);
        let mut instance = fmu.instantiate("arm-controller-fmi3").unwrap();
        instance
            .enter_initialization_mode(None, 0.0, Some(duration_s))
            .unwrap();
        instance.exit_initialization_mode().unwrap();
        Self {
            instance,
            inputs,
            outputs,
        }
    }
}

impl<const N: usize> SampledController<N> for Fmu3Controller<N> {
    fn output(
        &mut self,
        t_s: f64,
        measured: &ArmStateN<N>,
        r: &ReferenceSample<N>,
    ) -> Result<ControllerOutput<N>, SimError> {
        let mut values = Vec::with_capacity(5 * N);
        for v in [measured.q, measured.qd, r.q, r.qd, r.qdd] {
            values.extend_from_slice(v.as_slice());
        }
        self.instance
            .set_float64(&self.inputs, &values)
            .map_err(|e| external(t_s, &e))?;
        let mut out = vec![0.0; 6 * N];
        self.instance
            .get_float64(&self.outputs, &mut out)
            .map_err(|e| external(t_s, &e))?;
        let block = |k: usize| JointVectorN::<N>::from_column_slice(&out[k * N..(k + 1) * N]);
        Ok(ControllerOutput {
            tau: block(0),
            v_o: block(1),
            s: block(2),
            s_o: block(3),
            e1: block(4),
            e2: block(5),
            e2_rate_model: None,
            tau_terms: TorqueTerms::default(),
        })
    }

    fn advance(&mut self, t_s: f64, dt_s: f64) -> Result<(), SimError> {
        self.instance
            .do_step(t_s, dt_s)
            .map(|_| ())
            .map_err(|e| external(t_s, &e))
    }
}
