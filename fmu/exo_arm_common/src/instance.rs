//! [`ArmFmu`]: an arm FMU's instance, the model for the arm's joint count N chosen at
//! instantiation from `resources/` (one variant per N, every FMI call one `match`).

use std::fmt::Debug;

use fmi_export::description::Array;
use fmi_export::{
    CoSimulationModel, Fmi3Model, FmuError, InstantiationContext, ModelState, StateReader,
    StateWriter,
};

use crate::{ArmFmuError, ArmFmuKind, HostToken, Resources};

/// What an arm FMU's crate provides: its name and, for each N, its model and how the resources
/// build it.
pub trait ArmModels: 'static {
    /// The FMU's names (identifier, manifest, packing command).
    const KIND: ArmFmuKind;

    /// The model of an N-joint arm.
    type Model<const N: usize>: CoSimulationModel + Debug;

    /// The model for N joints from the resources (N = `resources.manifest.joints`), its GUID or
    /// instantiation token checked against `host`.
    fn build<const N: usize>(
        resources: &Resources,
        host: HostToken<'_>,
    ) -> Result<Self::Model<N>, ArmFmuError>;

    /// The FMI 3.0 variable with value reference `vr` of the N-joint model.
    fn array<const N: usize>(vr: u32) -> Option<Array>;
}

/// The FMU's instance: the model for the arm's joint count, chosen at instantiation.
#[allow(clippy::large_enum_variant)] // one instance per FMU; the largest variant is the one used
pub enum ArmFmu<F: ArmModels> {
    /// 1 joint.
    J1(F::Model<1>),
    /// 2 joints.
    J2(F::Model<2>),
    /// 3 joints.
    J3(F::Model<3>),
    /// 4 joints.
    J4(F::Model<4>),
    /// 5 joints.
    J5(F::Model<5>),
    /// 6 joints.
    J6(F::Model<6>),
    /// 7 joints.
    J7(F::Model<7>),
}

/// `$body` with `$m` bound to the model of whichever variant `$self` is, and the const `$n` to
/// its joint count.
macro_rules! each {
    ($self:expr, $m:ident, $n:ident => $body:expr) => {
        match $self {
            ArmFmu::J1($m) => {
                const $n: usize = 1;
                $body
            }
            ArmFmu::J2($m) => {
                const $n: usize = 2;
                $body
            }
            ArmFmu::J3($m) => {
                const $n: usize = 3;
                $body
            }
            ArmFmu::J4($m) => {
                const $n: usize = 4;
                $body
            }
            ArmFmu::J5($m) => {
                const $n: usize = 5;
                $body
            }
            ArmFmu::J6($m) => {
                const $n: usize = 6;
                $body
            }
            ArmFmu::J7($m) => {
                const $n: usize = 7;
                $body
            }
        }
    };
    ($self:expr, $m:ident => $body:expr) => {
        each!($self, $m, _N => $body)
    };
}

impl<F: ArmModels> ArmFmu<F> {
    /// The joint count.
    pub fn joints(&self) -> usize {
        each!(self, _m, N => N)
    }

    /// Reads `resources/` of `context` ([`Resources::read`]) and builds the model for the arm's
    /// N, its token checked against the host's.
    pub fn from_resources(context: &InstantiationContext) -> Result<Self, ArmFmuError> {
        let folder = context
            .resource_folder
            .as_deref()
            .ok_or(ArmFmuError::NoResources {
                manifest: F::KIND.manifest_file,
            })?;
        let resources = Resources::read(folder, &F::KIND)?;
        let host = HostToken::of(context, &F::KIND);
        let r = &resources;
        Ok(match resources.manifest.joints {
            1 => Self::J1(F::build::<1>(r, host)?),
            2 => Self::J2(F::build::<2>(r, host)?),
            3 => Self::J3(F::build::<3>(r, host)?),
            4 => Self::J4(F::build::<4>(r, host)?),
            5 => Self::J5(F::build::<5>(r, host)?),
            6 => Self::J6(F::build::<6>(r, host)?),
            7 => Self::J7(F::build::<7>(r, host)?),
            // Refused when the manifest was read.
            other => {
                return Err(crate::manifest::manifest_error(
                    &F::KIND,
                    format!("`joints` = {other} must be from 1 to 7"),
                ))
            }
        })
    }
}

impl<F: ArmModels> Clone for ArmFmu<F> {
    fn clone(&self) -> Self {
        match self {
            Self::J1(m) => Self::J1(m.clone()),
            Self::J2(m) => Self::J2(m.clone()),
            Self::J3(m) => Self::J3(m.clone()),
            Self::J4(m) => Self::J4(m.clone()),
            Self::J5(m) => Self::J5(m.clone()),
            Self::J6(m) => Self::J6(m.clone()),
            Self::J7(m) => Self::J7(m.clone()),
        }
    }
}

impl<F: ArmModels> Debug for ArmFmu<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        each!(self, m => m.fmt(f))
    }
}

impl<F: ArmModels> CoSimulationModel for ArmFmu<F> {
    const MODEL_IDENTIFIER: &'static str = F::KIND.model_identifier;
    const GUID_FROM_RESOURCES: bool = true;

    /// The binary's token in its FMU states (the GUID of a description depends on the arm, which
    /// the instance checks at instantiation; a state restores only into an instance of the same
    /// joint count, [`Self::deserialize`]).
    fn guid() -> String {
        format!("{} {}", F::KIND.model_identifier, env!("CARGO_PKG_VERSION"))
    }

    fn instantiate(context: &InstantiationContext) -> Result<Self, FmuError> {
        Self::from_resources(context).map_err(|e| FmuError::error(e.to_string()))
    }

    fn setup_experiment(
        &mut self,
        start_time_s: f64,
        stop_time_s: Option<f64>,
        tolerance: Option<f64>,
    ) -> Result<(), FmuError> {
        each!(self, m => m.setup_experiment(start_time_s, stop_time_s, tolerance))
    }

    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        each!(self, m => m.exit_initialization_mode())
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        each!(self, m => m.get_real(vr))
    }

    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError> {
        each!(self, m => m.set_real(state, vr, value))
    }

    fn get_real_run(&mut self, first_vr: u32, out: &mut [f64]) -> Result<(), FmuError> {
        each!(self, m => m.get_real_run(first_vr, out))
    }

    fn set_real_run(&mut self, state: ModelState, vr: u32, values: &[f64]) -> Result<(), FmuError> {
        each!(self, m => m.set_real_run(state, vr, values))
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        each!(self, m => m.get_integer(vr))
    }

    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError> {
        each!(self, m => m.set_integer(state, vr, value))
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        each!(self, m => m.get_boolean(vr))
    }

    fn set_boolean(&mut self, state: ModelState, vr: u32, value: bool) -> Result<(), FmuError> {
        each!(self, m => m.set_boolean(state, vr, value))
    }

    fn do_step(&mut self, current_time_s: f64, step_s: f64) -> Result<(), FmuError> {
        each!(self, m => m.do_step(current_time_s, step_s))
    }

    fn time_s(&self) -> f64 {
        each!(self, m => m.time_s())
    }

    fn reset(&mut self) -> Result<(), FmuError> {
        each!(self, m => m.reset())
    }

    fn serialize(&self, w: &mut StateWriter) {
        w.u64(self.joints() as u64);
        each!(self, m => m.serialize(w));
    }

    fn deserialize(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let joints = r.u64()?;
        if joints != self.joints() as u64 {
            return Err(format!(
                "serialized state of a {joints}-joint arm {}, this instance's arm has {} joints",
                F::KIND.what,
                self.joints()
            ));
        }
        each!(self, m => m.deserialize(r))
    }
}

impl<F: ArmModels> Fmi3Model for ArmFmu<F> {
    /// The binary's token, as [`CoSimulationModel::guid`]: the export layer does not check it
    /// (`GUID_FROM_RESOURCES`); the instance checks the host's token against the FMI 3.0
    /// description its resources give ([`ArmModels::build`]).
    fn instantiation_token() -> String {
        Self::guid()
    }

    fn array(&self, vr: u32) -> Option<Array> {
        each!(self, _m, N => F::array::<N>(vr))
    }
}
