//! The arm plant FMUs (`exofmu fmu arm-plant`, built by `bash fmu/exo_arm_plant/build.sh`: FMI
//! 2.0 `ARM.fmu` and FMI 3.0 `ARM-fmi3.fmu`) for the planar 2-link (N = 2) and the Panda (N = 7),
//! each packed with its example scenario's plant:
//!
//! - stepped through `fmi_import` (FMI 2.0, and FMI 3.0 with its joint vectors as arrays of N)
//!   with a given torque sequence (and a `tau_d` input), the q, q̇ and q̈ of both versions equal
//!   the native `AnalyticPlant<RigidBodyModel<N>, N>` of `exofmu run --plant rigid` bit for bit;
//! - with the arm controller FMU (`bash fmu/exo_arm_controller/build.sh`) in exo_sim's sampled
//!   loop, the scenario's reference fed by the loop: q, q̇, τ, v_o, s, s_o equal the native rigid
//!   run bit for bit, FMI 2.0 controller with FMI 2.0 plant and FMI 3.0 with FMI 3.0 (and
//!   `target/arm-plant-replay/ARM.csv` is written for `tests/python/test_arm_plant_fmu.py`);
//! - the two FMUs alone in `cosim_master::master` (the ordered scheme): the arm controller FMU
//!   has no reference of its own and a system of two FMUs has no reference source, so the
//!   controller's `q_ref` inputs hold the set point x_d(0) (start values) and ẋ_d = ẍ_d = 0; the
//!   native loop given the same constant reference equals the master's trace bit for bit;
//! - bad resources are refused at instantiation naming the file, joint or rule, in both versions.

#![allow(clippy::unwrap_used)]

mod arm;
mod common;

use std::path::Path;

use arm::{archive, controller, root, scenario, Version};
use cosim_master::system::{Component, Connection, Endpoint, StartValue, SystemSpec, Value};
use cosim_master::{FmuInstance, LoadedFmu, ValueType};
use exo_control::{SinusoidParameters, SinusoidReference};
use exo_model::{ArmStateN, JointVectorN};
use exo_rigid::{ArmDescription, RigidBodyModel};
use exo_sim::{AnalyticPlant, Plant, Recording, Scenario, SimError};
use fmi_import::InstanceOptions;

const STEP_S: f64 = 1.25e-4;

fn model<const N: usize>(arm: &str) -> RigidBodyModel<N> {
    let desc = ArmDescription::load(&root().join(format!("models/arms/{arm}.toml"))).unwrap();
    RigidBodyModel::<N>::new(&desc).unwrap()
}

/// The rigid-body plant `exofmu run --plant rigid` builds (crates/exo_cli/src/arm_run.rs).
fn native_plant<const N: usize>(
    sc: &Scenario<N>,
    model: RigidBodyModel<N>,
) -> AnalyticPlant<RigidBodyModel<N>, N> {
    AnalyticPlant::new(
        model,
        sc.plant_load(),
        sc.simulation.plant_substeps,
        sc.initial_arm_state(),
    )
}

/// The arm plant FMU of either version as an exo_sim plant of N joints, through the master's
/// version-independent [`FmuInstance`] (`cosim_master::FmuPlant` is the paper's 5): FMI 2.0 sees
/// `tau[1]` … `tau[N]` as N scalars, FMI 3.0 `tau` as one Float64 array of N.
struct FmuArmPlant<const N: usize> {
    instance: Box<dyn FmuInstance>,
    /// The value references of tau, tau_d, q, qd, qdd: N scalars each (FMI 2.0) or one array of
    /// N (FMI 3.0).
    vr: [Vec<u32>; 5],
    state: ArmStateN<N>,
    time_s: f64,
}

impl<const N: usize> FmuArmPlant<N> {
    /// `target/fmu/exo_arm_plant-ARM(-fmi3).fmu`, instantiated with the packed start values,
    /// initialized at t = 0.
    fn start(arm: &str, version: Version) -> Self {
        let fmu = LoadedFmu::from_file(&archive("exo_arm_plant", arm, version)).unwrap();
        let vr = |base: &str| match fmu.port(base) {
            Some(array) => {
                assert_eq!(array.elements, N, "{base} is an array of N");
                vec![array.value_reference]
            }
            None => (1..=N)
                .map(|i| fmu.port(&format!("{base}[{i}]")).unwrap().value_reference)
                .collect(),
        };
        let mut instance = fmu
            .instantiate("arm-plant", InstanceOptions::default())
            .unwrap();
        instance.enter_initialization(0.0, None).unwrap();
        instance.exit_initialization().unwrap();
        let mut plant = Self {
            instance,
            vr: ["tau", "tau_d", "q", "qd", "qdd"].map(vr),
            state: ArmStateN::default(),
            time_s: 0.0,
        };
        plant.read_state();
        plant
    }

    fn read_state(&mut self) {
        let s = &mut self.state;
        self.instance
            .get_real(&self.vr[2], s.q.as_mut_slice())
            .unwrap();
        self.instance
            .get_real(&self.vr[3], s.qd.as_mut_slice())
            .unwrap();
    }

    fn set_tau_d(&mut self, tau_d: &JointVectorN<N>) {
        self.instance
            .set_real(&self.vr[1], tau_d.as_slice())
            .unwrap();
    }
}

/// An error of an FMU plant as the loop's error at `time_s`.
pub fn external(time_s: f64, e: &fmi_import::Fmi2Error) -> SimError {
    SimError::External {
        time_s,
        message: e.to_string(),
    }
}

impl<const N: usize> Plant<N> for FmuArmPlant<N> {
    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn state(&self) -> ArmStateN<N> {
        self.state
    }

    fn step(&mut self, tau: &JointVectorN<N>, dt_s: f64) -> Result<(), SimError> {
        let t = self.time_s;
        self.instance
            .set_real(&self.vr[0], tau.as_slice())
            .map_err(|e| external(t, &e))?;
        self.instance
            .do_step(t, dt_s)
            .map_err(|e| external(t, &e))?;
        self.read_state();
        self.time_s = t + dt_s;
        Ok(())
    }

    fn acceleration(&mut self, tau: &JointVectorN<N>) -> Result<JointVectorN<N>, SimError> {
        let t = self.time_s;
        self.instance
            .set_real(&self.vr[0], tau.as_slice())
            .map_err(|e| external(t, &e))?;
        let mut qdd = JointVectorN::<N>::zeros();
        self.instance
            .get_real(&self.vr[4], qdd.as_mut_slice())
            .map_err(|e| external(t, &e))?;
        Ok(qdd)
    }
}

fn bits<const N: usize>(v: &JointVectorN<N>) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// `steps` steps of τ_k,i = amplitude sin(0.01 k + i) (with the constant input `tau_d`) on the
/// FMI 2.0 and the FMI 3.0 FMU and on the native plant under τ − τ_d; q, q̇ after every step and
/// q̈ before it equal bit for bit, the three of them.
fn torques_like_native<const N: usize>(arm: &str, amplitude_nm: f64, tau_d: JointVectorN<N>) {
    let sc = scenario::<N>(arm, 1.0);
    let mut native = native_plant(&sc, model::<N>(arm));
    let mut fmi2 = FmuArmPlant::<N>::start(arm, Version::Fmi2);
    let mut fmi3 = FmuArmPlant::<N>::start(arm, Version::Fmi3);
    fmi2.set_tau_d(&tau_d);
    fmi3.set_tau_d(&tau_d);
    let plants: [(&str, &mut dyn Plant<N>); 2] = [("FMI 2.0", &mut fmi2), ("FMI 3.0", &mut fmi3)];
    for (version, plant) in plants {
        assert_eq!(
            bits(&plant.state().q),
            bits(&native.state().q),
            "{arm} {version}: q(0)"
        );
    }
    let steps = 4000;
    for k in 0..steps {
        let tau =
            JointVectorN::<N>::from_fn(|i, _| amplitude_nm * (0.01 * k as f64 + i as f64).sin());
        let net = tau - tau_d;
        let b = native.acceleration(&net).unwrap();
        native.step(&net, STEP_S).unwrap();
        let y = native.state();
        let plants: [(&str, &mut dyn Plant<N>); 2] =
            [("FMI 2.0", &mut fmi2), ("FMI 3.0", &mut fmi3)];
        for (version, plant) in plants {
            let a = plant.acceleration(&tau).unwrap();
            assert_eq!(bits(&a), bits(&b), "{arm} {version}: qdd before step {k}");
            plant.step(&tau, STEP_S).unwrap();
            let x = plant.state();
            assert_eq!(
                (bits(&x.q), bits(&x.qd)),
                (bits(&y.q), bits(&y.qd)),
                "{arm} {version}: after step {k}: {x:?} vs {y:?}"
            );
        }
    }
    // The run moved the arm (a test of a resting arm could not fail).
    let moved = (fmi3.state().q - sc.initial_arm_state().q).norm();
    assert!(moved > 1e-3, "{arm}: the arm moved by {moved} rad only");
}

#[test]
fn the_planar_2link_plant_fmu_steps_as_the_native_rigid_plant_bit_for_bit() {
    torques_like_native::<2>("planar-2link", 8.0, JointVectorN::zeros());
    torques_like_native::<2>("planar-2link", 8.0, JointVectorN::from([0.25, -0.5]));
}

#[test]
fn the_panda_plant_fmu_steps_as_the_native_rigid_plant_bit_for_bit() {
    torques_like_native::<7>("panda", 2.0, JointVectorN::zeros());
    torques_like_native::<7>(
        "panda",
        2.0,
        JointVectorN::from_fn(|i, _| 0.1 * (i as f64 + 1.0)),
    );
}

/// The controller and the plant FMU of `version` in exo_sim's sampled loop equal the native rigid
/// loop bit for bit.
fn controller_and_plant_fmus_like_native<const N: usize>(arm: &str, version: Version) {
    let sc = scenario::<N>(arm, 1.0);
    let m = model::<N>(arm);
    let native = sc
        .build_with_models(m, native_plant(&sc, m))
        .unwrap()
        .run()
        .unwrap();
    let mut controller = controller::<N>(arm, &sc, version);
    let mut setup = sc
        .build_with_models(m, FmuArmPlant::<N>::start(arm, version))
        .unwrap();
    let cosim = common::run_with(&mut controller, &mut setup);
    assert!(cosim.samples.len() > 1000, "{arm}: {}", cosim.samples.len());
    common::assert_same_run(&format!("{arm} {version:?}"), &native, &cosim);
    if version == Version::Fmi2 {
        write_replay(arm, &native);
    }
}

/// `target/arm-plant-replay/ARM.csv`: each period's τ and the state it was applied at (every value
/// in Rust's shortest round-trip form), for `tests/python/test_arm_plant_fmu.py` to replay.
fn write_replay<const N: usize>(arm: &str, run: &Recording<N>) {
    let mut header = vec!["t_s".to_owned()];
    for base in ["tau", "q", "qd"] {
        header.extend((1..=N).map(|i| format!("{base}[{i}]")));
    }
    let mut text = header.join(",") + "\n";
    for s in &run.samples {
        let mut row = vec![format!("{:?}", s.t_s)];
        for v in [s.tau, s.q, s.qd] {
            row.extend(v.iter().map(|x| format!("{x:?}")));
        }
        text += &(row.join(",") + "\n");
    }
    let dir = root().join("target/arm-plant-replay");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(format!("{arm}.csv")), text).unwrap();
}

#[test]
fn the_planar_2link_controller_and_plant_fmus_equal_the_native_rigid_run_bit_for_bit() {
    controller_and_plant_fmus_like_native::<2>("planar-2link", Version::Fmi2);
}

#[test]
fn the_panda_controller_and_plant_fmus_equal_the_native_rigid_run_bit_for_bit() {
    controller_and_plant_fmus_like_native::<7>("panda", Version::Fmi2);
}

#[test]
fn the_planar_2link_fmi3_controller_and_plant_fmus_equal_the_native_rigid_run_bit_for_bit() {
    controller_and_plant_fmus_like_native::<2>("planar-2link", Version::Fmi3);
}

#[test]
fn the_panda_fmi3_controller_and_plant_fmus_equal_the_native_rigid_run_bit_for_bit() {
    controller_and_plant_fmus_like_native::<7>("panda", Version::Fmi3);
}

/// Controller + plant FMUs of `arm` as a system: τ → plant, q, q̇ → controller, and the
/// controller's reference inputs held at the set point `q_ref` by start values.
fn system<const N: usize>(arm: &str, q_ref: &JointVectorN<N>, stop_s: f64) -> SystemSpec {
    let joint = |base: &str, i: usize| format!("{base}[{}]", i + 1);
    let connect = |from: &str, to: &str, base: &str, i: usize| Connection {
        from: Endpoint::new(from, &joint(base, i)),
        to: Endpoint::new(to, &joint(base, i)),
        value_type: ValueType::Real,
    };
    let mut connections = Vec::new();
    for i in 0..N {
        connections.push(connect("controller", "plant", "tau", i));
        connections.push(connect("plant", "controller", "q", i));
        connections.push(connect("plant", "controller", "qd", i));
    }
    SystemSpec {
        name: format!("arm_closed_loop_{arm}"),
        components: vec![
            Component {
                name: "controller".into(),
                source: format!("exo_arm_controller-{arm}.fmu"),
                start_values: (0..N)
                    .map(|i| StartValue {
                        variable: joint("q_ref", i),
                        value: Value::Real(q_ref[i]),
                    })
                    .collect(),
            },
            Component {
                name: "plant".into(),
                source: format!("exo_arm_plant-{arm}.fmu"),
                start_values: Vec::new(),
            },
        ],
        connections,
        step_s: STEP_S,
        start_s: 0.0,
        stop_s,
    }
}

fn master_like_native<const N: usize>(arm: &str) {
    let duration_s = 0.5;
    let mut sc = scenario::<N>(arm, duration_s);
    let m = model::<N>(arm);
    // The plant keeps the scenario's load (its human intent is the sinusoid it was packed with).
    let plant = native_plant(&sc, m);
    let set_point = sc.reference.sample(0.0).q;
    // x_d = o_i + 0 sin(..) = o_i exactly; ẋ_d, ẍ_d are ±0 where the FMU inputs hold +0: the
    // comparison below is what shows that the sign of these zeros changes no bit here.
    sc.reference = SinusoidReference::new(SinusoidParameters {
        amplitude_rad: 0.0,
        angular_frequency_rad_per_s: 1.0,
        phase_step_rad: 0.0,
        offset_rad: 0.0,
    })
    .with_offsets(set_point.into());
    assert_eq!(sc.reference.sample(0.3).q, set_point);
    let native = sc.build_with_models(m, plant).unwrap().run().unwrap();
    let spec = system::<N>(arm, &set_point, duration_s);
    let trace = cosim_master::master::simulate(&spec, &root().join("target/fmu")).unwrap();
    assert_eq!(trace.time_s.len(), native.samples.len(), "{arm}: rows");
    let column = |name: String| trace.column(&name).unwrap();
    for i in 0..N {
        let j = i + 1;
        let (q, qd, tau) = (
            column(format!("plant.q[{j}]")),
            column(format!("plant.qd[{j}]")),
            column(format!("controller.tau[{j}]")),
        );
        for (k, s) in native.samples.iter().enumerate() {
            assert_eq!(trace.time_s[k], s.t_s, "{arm}: t at row {k}");
            assert_eq!(
                (q[k].to_bits(), qd[k].to_bits(), tau[k].to_bits()),
                (s.q[i].to_bits(), s.qd[i].to_bits(), s.tau[i].to_bits()),
                "{arm}: joint {j} at t = {}",
                s.t_s
            );
        }
    }
    // The loop regulated: the error at the end is far below the initial 0.1 rad.
    let last = native.samples.last().unwrap();
    let e1 = (last.q - set_point).amax();
    assert!(e1 < 0.05, "{arm}: |e1| = {e1} rad at the end");
}

#[test]
fn the_planar_2link_fmus_in_the_master_equal_the_native_loop_bit_for_bit() {
    master_like_native::<2>("planar-2link");
}

#[test]
fn the_panda_fmus_in_the_master_equal_the_native_loop_bit_for_bit() {
    master_like_native::<7>("panda");
}

/// Instantiates `arm`'s plant FMU of each version after `tamper` has changed its unpacked
/// `resources/`; the two errors ([`arm::refused`]).
fn refused(arm: &str, tamper: impl Fn(&Path)) -> [String; 2] {
    arm::refused("exo_arm_plant", arm, tamper)
}

fn edit(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    let changed = text.replacen(from, to, 1);
    assert_ne!(changed, text, "{} has no `{from}`", path.display());
    std::fs::write(path, changed).unwrap();
}

#[test]
fn a_urdf_joint_without_its_parent_link_is_refused_naming_the_link() {
    for err in refused("planar-2link", |res| {
        edit(
            &res.join("planar-2link.urdf"),
            r#"<parent link="link1"/>"#,
            r#"<parent link="no_such_link"/>"#,
        );
    }) {
        assert!(err.contains("no_such_link"), "{err}");
        assert!(err.contains("resources/planar-2link.toml"), "{err}");
    }
}

#[test]
fn an_arm_of_another_joint_count_than_the_model_description_is_refused() {
    for err in refused("planar-2link", |res| {
        let arms = root().join("models/arms");
        for f in ["panda.toml", "panda.urdf"] {
            std::fs::copy(arms.join(f), res.join(f)).unwrap();
        }
        edit(
            &res.join("exo_arm_plant.toml"),
            "planar-2link.toml",
            "panda.toml",
        );
    }) {
        assert!(
            err.contains("has 7 movable joints, but the modelDescription declares 2"),
            "{err}"
        );
    }
}

#[test]
fn a_missing_resources_file_is_refused_naming_it() {
    for err in refused("panda", |res| {
        std::fs::remove_file(res.join("panda.urdf")).unwrap()
    }) {
        assert!(err.contains("panda.urdf"), "{err}");
    }
    for err in refused("panda", |res| {
        std::fs::remove_file(res.join("exo_arm_plant.toml")).unwrap();
    }) {
        assert!(
            err.contains("cannot read resources/exo_arm_plant.toml"),
            "{err}"
        );
    }
}

#[test]
fn a_changed_start_value_in_resources_is_a_guid_mismatch() {
    let [fmi2, fmi3] = refused("planar-2link", |res| {
        edit(
            &res.join("exo_arm_plant.toml"),
            "\"k_s[2]\" = 0.0",
            "\"k_s[2]\" = 1.0",
        );
    });
    assert!(fmi2.contains("wrong GUID"), "{fmi2}");
    assert!(fmi3.contains("wrong instantiationToken"), "{fmi3}");
}

#[test]
fn a_start_value_against_the_rules_is_refused_naming_the_variable() {
    for err in refused("planar-2link", |res| {
        edit(
            &res.join("exo_arm_plant.toml"),
            "rk4_substeps = 1.0",
            "rk4_substeps = 0.0",
        );
    }) {
        assert!(err.contains("`rk4_substeps` must be >= 1"), "{err}");
    }
    for err in refused("planar-2link", |res| {
        edit(
            &res.join("exo_arm_plant.toml"),
            "max_abs_q = ",
            "max_abs_q = -",
        );
    }) {
        assert!(err.contains("`max_abs_q` must be > 0"), "{err}");
    }
    for err in refused("planar-2link", |res| {
        let manifest = res.join("exo_arm_plant.toml");
        let text = std::fs::read_to_string(&manifest).unwrap();
        std::fs::write(&manifest, text + "\"k_s[3]\" = 1.0\n").unwrap();
    }) {
        assert!(
            err.contains("`start.\"k_s[3]\"` is not a parameter of the 2-joint plant"),
            "{err}"
        );
    }
}
