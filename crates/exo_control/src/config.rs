//! One controller's configuration, as data: the law, the NTSMC gains, the practical variant, the
//! observer and the torque limits. A scenario embeds it (its `[law]`, `[controller]`,
//! `[variant]`, `[observer]` and `[actuator]` tables) and the controller FMU's parameters are its
//! fields; [`ControllerConfig::build`] turns either into a controller.
//!
//! Errors name the field relative to this configuration (`controller.m1`, `variant.phi_epsilon`);
//! a caller with other names (the FMU's variables) maps [`ControlError::field`] to its own.

use exo_model::{ArmDynamics, JointVectorN};
use serde::Deserialize;

use crate::baseline_ftdo::BaselineFtdoController;
use crate::bounds::FixedTimeBounds;
use crate::control_law::ControlLaw;
use crate::controller::FixedTimeController;
use crate::gains::NtsmcGains;
use crate::law::{BaselineController, BaselineGains, BaselineKind};
use crate::observer::{ObserverConfig, ObserverKind};
use crate::variant::{ObserverDiscretization, VariantConfig};
use crate::ControlError;

/// Which control law runs (`[law] kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LawKind {
    /// The paper's NTSMC (eqs 19-21) with the configured observer.
    #[default]
    Ntsmc,
    /// The NTSMC without its fixed-time terms (b = 0), with the configured observer.
    FiniteTimeNtsm,
    /// PD + gravity compensation on the nominal model (`kp` N·m/rad, `kd` N·m·s/rad).
    PdGravity,
    /// Computed torque with PD feedback on the nominal model (`kp` 1/s², `kd` 1/s).
    ComputedTorque,
    /// PD + gravity with the `[observer]`'s estimate fed forward (−M̂ v_o).
    PdGravityFtdo,
    /// Computed torque with the `[observer]`'s estimate fed forward (ẍ_d − … − v_o).
    ComputedTorqueFtdo,
}

/// The `[law]` table: the paper's controller unless it names a baseline.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawConfig<const N: usize = 5> {
    /// Which law.
    #[serde(default)]
    pub kind: LawKind,
    /// Proportional gains of a baseline, one per joint.
    #[serde(default, deserialize_with = "exo_model::per_joint::deserialize_option")]
    pub kp: Option<[f64; N]>,
    /// Derivative gains of a baseline, one per joint.
    #[serde(default, deserialize_with = "exo_model::per_joint::deserialize_option")]
    pub kd: Option<[f64; N]>,
}

impl<const N: usize> Default for LawConfig<N> {
    fn default() -> Self {
        Self {
            kind: LawKind::default(),
            kp: None,
            kd: None,
        }
    }
}

impl<const N: usize> LawConfig<N> {
    /// Whether the law is the NTSMC (in either form), which takes no kp or kd.
    pub fn is_ntsmc(&self) -> bool {
        matches!(self.kind, LawKind::Ntsmc | LawKind::FiniteTimeNtsm)
    }
}

/// Actuator limits (`[actuator]`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorConfig<const N: usize = 5> {
    /// |τ_i| ≤ limit_i (N·m), one per joint; the observer is fed the clipped torque.
    #[serde(deserialize_with = "exo_model::per_joint::deserialize")]
    pub torque_limits_nm: [f64; N],
}

/// A controller's configuration (see the module documentation). No `deny_unknown_fields`: a
/// scenario flattens it into its own top level and refuses the keys neither of them knows.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ControllerConfig<const N: usize = 5> {
    /// Which law (`[law]`; default: the NTSMC).
    #[serde(default)]
    pub law: LawConfig<N>,
    /// NTSMC gains (`[controller]`).
    #[serde(rename = "controller")]
    pub gains: NtsmcGains,
    /// Practical form of the NTSMC law (`[variant]`; default: the paper's).
    #[serde(default)]
    pub variant: VariantConfig,
    /// Observer choice and gains (`[observer]`).
    pub observer: ObserverConfig,
    /// Optional torque limits (`[actuator]`).
    #[serde(default)]
    pub actuator: Option<ActuatorConfig<N>>,
}

impl<const N: usize> ControllerConfig<N> {
    /// The validated controller on the nominal model `nominal`: the law it names, with the
    /// variant and the torque limits; errors name the field as `<table>.<key>`.
    pub fn build<A: ArmDynamics<N>>(&self, nominal: A) -> Result<ControlLaw<A, N>, ControlError> {
        match self.law.kind {
            LawKind::Ntsmc => Ok(ControlLaw::Ntsmc(self.ntsmc(nominal, false)?)),
            LawKind::FiniteTimeNtsm => Ok(ControlLaw::Ntsmc(self.ntsmc(nominal, true)?)),
            LawKind::PdGravity => Ok(ControlLaw::Baseline(
                self.baseline(nominal, BaselineKind::PdGravity)?,
            )),
            LawKind::ComputedTorque => Ok(ControlLaw::Baseline(
                self.baseline(nominal, BaselineKind::ComputedTorque)?,
            )),
            LawKind::PdGravityFtdo => self.baseline_ftdo(nominal, BaselineKind::PdGravity),
            LawKind::ComputedTorqueFtdo => {
                self.baseline_ftdo(nominal, BaselineKind::ComputedTorque)
            }
        }
    }

    /// The NTSMC of this configuration (whatever `law.kind` says), in its finite-time form if
    /// `finite_time`.
    pub fn ntsmc<A: ArmDynamics<N>>(
        &self,
        nominal: A,
        finite_time: bool,
    ) -> Result<FixedTimeController<A, N>, ControlError> {
        let observer = self.observer.build().map_err(|e| e.in_table("observer"))?;
        let variant = self.variant.build().map_err(|e| e.in_table("variant"))?;
        let mut c = FixedTimeController::new(nominal, self.gains, observer)
            .map_err(|e| e.in_table("controller"))?
            .with_variant(variant);
        if finite_time {
            c = c.with_finite_time_surface();
        }
        match self.torque_limits() {
            Some(l) => c.with_torque_limits(l).map_err(|e| e.in_table("actuator")),
            None => Ok(c),
        }
    }

    /// The baseline of `kind` with the `[law]` gains and the torque limits.
    fn baseline<A: ArmDynamics<N>>(
        &self,
        nominal: A,
        kind: BaselineKind,
    ) -> Result<BaselineController<A, N>, ControlError> {
        let c = BaselineController::new(nominal, self.baseline_gains(kind)?)
            .map_err(|e| e.in_table("law"))?;
        match self.torque_limits() {
            Some(l) => c.with_torque_limits(l).map_err(|e| e.in_table("actuator")),
            None => Ok(c),
        }
    }

    /// The baseline fed by the `[observer]`, which is advanced as the paper's (explicit Euler, no
    /// layer): a `[variant]` that changes the observer is refused rather than silently ignored.
    fn baseline_ftdo<A: ArmDynamics<N>>(
        &self,
        nominal: A,
        kind: BaselineKind,
    ) -> Result<ControlLaw<A, N>, ControlError> {
        let v = &self.variant;
        if v.observer_boundary_layer.is_some()
            || v.observer_discretization != ObserverDiscretization::Explicit
        {
            return Err(ControlError::InvalidGain {
                table: "variant".to_owned(),
                field: "observer_discretization",
                rule: "a baseline fed by the observer runs the paper's explicit observer without a layer",
                got: format!(
                    "{:?}, observer_boundary_layer = {:?}",
                    v.observer_discretization, v.observer_boundary_layer
                ),
            });
        }
        let observer = self.observer.build().map_err(|e| e.in_table("observer"))?;
        Ok(ControlLaw::BaselineFtdo(BaselineFtdoController::new(
            self.baseline(nominal, kind)?,
            observer,
        )))
    }

    fn baseline_gains(&self, kind: BaselineKind) -> Result<BaselineGains<N>, ControlError> {
        let missing = |field| ControlError::InvalidGain {
            table: "law".to_owned(),
            field,
            rule: "required when law.kind names a baseline",
            got: "missing".to_owned(),
        };
        Ok(BaselineGains {
            kind,
            kp: self.law.kp.ok_or_else(|| missing("kp"))?,
            kd: self.law.kd.ok_or_else(|| missing("kd"))?,
        })
    }

    /// The torque limits, if any (N·m).
    pub fn torque_limits(&self) -> Option<JointVectorN<N>> {
        self.actuator
            .map(|a| JointVectorN::from(a.torque_limits_nm))
    }

    /// The paper's fixed-time bounds, if the law is the NTSMC, the observer is the FTDO and
    /// `observer.disturbance_rate_bound` is set (which also checks g > 4 L).
    pub fn bounds(&self) -> Result<Option<FixedTimeBounds>, ControlError> {
        if self.law.kind != LawKind::Ntsmc {
            return Ok(None);
        }
        match (
            self.observer.kind,
            self.observer.fixed_time,
            self.observer.disturbance_rate_bound,
        ) {
            (ObserverKind::FixedTime, Some(gains), Some(l)) => {
                FixedTimeBounds::compute(&self.gains, &gains, l, N).map(Some)
            }
            _ => Ok(None),
        }
    }
}
