//! [`RapierArm`]: the multibody, its construction from an [`ArmDescription`], the [`Plant`] impl.

use exo_model::{forward_dynamics, ArmStateN, JointMatrixN, JointVectorN};
use exo_rigid::{ArmDescription, JointKind, RigidBodyModel};
use exo_sim::{Plant, PlantLoad, Scenario, SimError};
use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::prelude::{
    GenericJointBuilder, JointAxesMask, JointAxis, MassProperties, MotorModel, Multibody,
    MultibodyJointHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
};

use crate::actuator::{
    scenario_actuator, Actuator, RapierSettings, ServoSetpoint, UNREACHABLE_MOTOR_VELOCITY,
};
use crate::RapierError;

/// Index of the revolute coordinate (free `ANG_X`) in `MultibodyJoint::coords`.
const REVOLUTE_COORD: usize = 3;
/// Index of the prismatic coordinate (free `LIN_X`).
const PRISMATIC_COORD: usize = 0;

/// One body of the chain as Rapier sees it, with the constants the hot path needs.
#[derive(Debug, Clone, Copy)]
struct Link {
    body: RigidBodyHandle,
    /// The body of the parent link; `None` for the fixed base (its reaction is dropped).
    parent_body: Option<RigidBodyHandle>,
    /// Index of the link in the multibody (`Multibody::link`).
    link_id: usize,
    /// Index of the joint's DOF in Rapier's generalized vectors (`assembly_id`).
    dof: usize,
    kind: JointKind,
    /// Joint axis in the body frame.
    axis_body: Vector,
    /// Centre of mass in the body frame (where a prismatic joint's force acts).
    com_body: Vector,
}

/// The arm as a Rapier reduced-coordinate multibody, loaded by τ_d + τ_h, as an [`exo_sim::Plant`].
///
/// See the crate documentation for the integrator and how torques are applied.
pub struct RapierArm<const N: usize = 5> {
    world: PhysicsWorld,
    /// Any joint of the chain: the handle through which the multibody is reached.
    chain: MultibodyJointHandle,
    links: [Link; N],
    joint_names: [String; N],
    /// The same arm in closed form, for [`Plant::acceleration`].
    model: RigidBodyModel<N>,
    load: PlantLoad<N>,
    /// τ_d and τ_h have zero gains: the load is exactly zero, so the step does not evaluate it.
    load_is_zero: bool,
    settings: RapierSettings,
    actuator: Actuator<N>,
    /// Per-joint [lower, upper] enforced by Rapier, if any.
    joint_limits: Option<[[f64; 2]; N]>,
    /// Steps that ended with the joint at or beyond a limit (see [`RapierArm::limit_steps`]).
    limit_steps: [usize; N],
    state: ArmStateN<N>,
    time_s: f64,
    /// The last step's start state, held load and size, for [`RapierArm::applied_torque_estimate_nm`].
    last_step: Option<StepRecord<N>>,
}

/// One joint motor's setting for a step (Rapier's `JointMotor` fields, force-based).
struct JointMotorCommand {
    target_pos: f64,
    target_vel: f64,
    stiffness: f64,
    damping: f64,
    max_force: f64,
}

/// What one step started from.
#[derive(Debug, Clone, Copy)]
struct StepRecord<const N: usize> {
    before: ArmStateN<N>,
    load_nm: JointVectorN<N>,
    dt_s: f64,
}

impl<const N: usize> std::fmt::Debug for RapierArm<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RapierArm")
            .field("joints", &self.joint_names)
            .field("settings", &self.settings)
            .field("actuator", &self.actuator.name())
            .field("time_s", &self.time_s)
            .field("state", &self.state)
            .finish_non_exhaustive()
    }
}

fn vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        vector(&iso.translation.vector),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w).normalize(),
    )
}

fn check_state<const N: usize>(
    state: &ArmStateN<N>,
    names: &[String; N],
) -> Result<(), RapierError> {
    for (quantity, v) in [("q", &state.q), ("qd", &state.qd)] {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(RapierError::InvalidState {
                quantity,
                joint: i + 1,
                name: names[i].clone(),
                value: v[i],
            });
        }
    }
    Ok(())
}

impl<const N: usize> RapierArm<N> {
    /// Builds the multibody of `desc` at `initial` (t = 0).
    ///
    /// A fixed base body plus one dynamic body per description body (no colliders, never
    /// sleeping), mass properties from the description, each joint a `GenericJoint` whose free
    /// axis (X of both joint frames) is the description's axis: `local_frame1 = joint_origin ·
    /// R(X → axis)`, `local_frame2 = R(X → axis)`, so `body_to_parent = joint_origin · Rot(axis,
    /// q)`, exactly the description's kinematics for any joint origin. Rapier's default joint
    /// damping (0.1 N·m·s/rad) is zeroed and the armature is set per DOF.
    pub fn new(
        desc: &ArmDescription,
        settings: RapierSettings,
        load: PlantLoad<N>,
        initial: ArmStateN<N>,
    ) -> Result<Self, RapierError> {
        settings.validate()?;
        let model = RigidBodyModel::<N>::new(desc)?;
        let joint_names: [String; N] = std::array::from_fn(|i| desc.bodies[i].joint.clone());
        check_state(&initial, &joint_names)?;
        let (mut world, base) = empty_world(desc, settings);
        let (bodies, joints) = insert_chain::<N>(&mut world, desc, base)?;
        let chain = *joints.last().ok_or_else(|| RapierError::Build {
            joint: "<arm>".to_owned(),
            reason: "the arm has no joints".to_owned(),
        })?;
        // The COM reads as 0 until this runs (rapier.md pitfall 8).
        for h in &bodies {
            world.bodies[*h].recompute_mass_properties_from_colliders(&world.colliders);
        }
        let links = configure_multibody(&mut world, desc, &bodies, &joints, chain)?;
        let mut arm = Self {
            world,
            chain,
            links,
            joint_names,
            model,
            load_is_zero: load.disturbance.amplitude_nm.iter().all(|a| *a == 0.0)
                && load.interaction.is_zero(),
            load,
            settings,
            actuator: Actuator::Torque,
            joint_limits: None,
            limit_steps: [0; N],
            state: initial,
            time_s: 0.0,
            last_step: None,
        };
        arm.set_state(&initial)?;
        Ok(arm)
    }

    /// The arm `scenario` describes on `desc`: its `[rapier]` settings and actuator
    /// ([`scenario_actuator`]), its load τ_d + τ_h and its initial state.
    pub fn for_scenario(
        desc: &ArmDescription,
        scenario: &Scenario<N>,
    ) -> Result<Self, RapierError> {
        let (settings, actuator) = scenario_actuator(scenario)?;
        let arm = Self::new(
            desc,
            settings,
            scenario.plant_load(),
            scenario.initial_arm_state(),
        )?
        .with_actuator(actuator)?;
        match scenario.rapier.as_ref().and_then(|r| r.joint_limits_rad) {
            Some(limits) => arm.with_joint_limits(limits),
            None => Ok(arm),
        }
    }

    /// The same arm with Rapier's joint limits on: per joint [lower, upper] (rad, or m for a
    /// prismatic joint), finite, lower < upper, the current state inside.
    ///
    /// Rapier enforces a limit with a one-sided PGS row that acts once the joint has passed it
    /// (soft, ERP/CFM from `joint_defaults`), in every mode. In `motor` and `servo` it also clamps
    /// the motor's target velocity to [(lower − q)/h, (upper − q)/h] on every substep: the
    /// saturated motor then brakes to reach the limit within one substep instead of pushing
    /// through, so near a limit it delivers less than |τ| ([`RapierArm::limit_steps`] counts
    /// those steps, [`RapierArm::applied_torque_estimate_nm`] shows the torque).
    pub fn with_joint_limits(mut self, limits: [[f64; 2]; N]) -> Result<Self, RapierError> {
        for (i, [lower, upper]) in limits.iter().copied().enumerate() {
            let name = &self.joint_names[i];
            if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                return Err(RapierError::InvalidSetting {
                    field: "joint_limits_rad",
                    rule: format!(
                        "joint {} (`{name}`): needs finite lower < upper, found [{lower}, {upper}]",
                        i + 1
                    ),
                });
            }
            let q = self.state.q[i];
            if !(lower..=upper).contains(&q) {
                return Err(RapierError::InvalidSetting {
                    field: "joint_limits_rad",
                    rule: format!(
                        "joint {} (`{name}`): the state q = {q} is outside [{lower}, {upper}]",
                        i + 1
                    ),
                });
            }
        }
        let links = self.links;
        let mb = multibody_of(&mut self.world.multibody_joints, self.chain)?;
        for (l, bounds) in links.iter().zip(limits) {
            let link = mb.link_mut(l.link_id).ok_or_else(missing_multibody)?;
            link.joint.data.set_limits(motor_axis(l.kind), bounds);
        }
        self.joint_limits = Some(limits);
        Ok(self)
    }

    /// Per joint, how many steps ended with the joint at a limit: beyond it, or within one
    /// substep's travel h·|q̇| (+1e-9) of it. Those are the steps in which Rapier's limit row or
    /// its motor target-velocity clamp acted. All zero without joint limits.
    pub fn limit_steps(&self) -> [usize; N] {
        self.limit_steps
    }

    /// The same arm driven through `actuator` ([`Actuator::Torque`] unless this is called).
    pub fn with_actuator(mut self, actuator: Actuator<N>) -> Result<Self, RapierError> {
        actuator.validate()?;
        self.actuator = actuator;
        let links = self.links;
        let mb = multibody_of(&mut self.world.multibody_joints, self.chain)?;
        for l in &links {
            let link = mb.link_mut(l.link_id).ok_or_else(missing_multibody)?;
            let data = &mut link.joint.data;
            // Configured on every step; off until then (and for good on the torque path).
            data.motor_axes = JointAxesMask::empty();
            data.set_motor_model(motor_axis(l.kind), MotorModel::ForceBased);
        }
        Ok(self)
    }

    /// How τ is applied.
    pub fn actuator(&self) -> &Actuator<N> {
        &self.actuator
    }

    /// The generalized force the joints received over the last step (N·m), on average, inferred
    /// from the motion: M(q̄) (q̇⁺ − q̇)/dt + C(q̄, q̄̇) q̄̇ + G(q̄) + τ_load, with the closed-form
    /// model at the step's midpoint state q̄, q̄̇ and the load held over the step. `None` before
    /// the first step.
    ///
    /// Rapier 0.36 does not write multibody motor impulses back (`unit_multibody_joint.rs`:
    /// "TODO: we don't support impulse writeback for internal constraints yet"; the motor's
    /// `impulse` stays 0), so this is how a motor's or servo's torque is read. It is exact up to
    /// Rapier's O(h) discretisation: on the torque path, where τ is known, it is within 1.2e-2 N·m
    /// of τ over 2 s of a PD saturating at the PUMA limits, h = 0.25 ms (`tests/actuators.rs`).
    pub fn applied_torque_estimate_nm(&self) -> Option<JointVectorN<N>> {
        let r = self.last_step?;
        let q = 0.5 * (r.before.q + self.state.q);
        let qd = 0.5 * (r.before.qd + self.state.qd);
        let qdd = (self.state.qd - r.before.qd) / r.dt_s;
        Some(
            self.model.mass_matrix(&q) * qdd
                + self.model.coriolis_matrix(&q, &qd) * qd
                + self.model.gravity(&q)
                + r.load_nm,
        )
    }

    /// Rapier's own `JointMotor::impulse` per joint after the last step (N·m·s). Rapier 0.36 never
    /// writes it for a multibody joint, so it reads 0 even while a motor works; kept so that a test
    /// notices when a Rapier release starts writing it back.
    pub fn motor_impulses(&self) -> Result<JointVectorN<N>, RapierError> {
        let (mb, _) = self
            .world
            .multibody_joints
            .get(self.chain)
            .ok_or_else(missing_multibody)?;
        let mut out = JointVectorN::zeros();
        for (i, l) in self.links.iter().enumerate() {
            let link = mb.link(l.link_id).ok_or_else(missing_multibody)?;
            out[i] = link.joint.data.motors[motor_axis(l.kind) as usize].impulse;
        }
        Ok(out)
    }

    /// Moves the arm to `state` (time unchanged).
    pub fn set_state(&mut self, state: &ArmStateN<N>) -> Result<(), RapierError> {
        check_state(state, &self.joint_names)?;
        let links = self.links;
        let PhysicsWorld {
            bodies,
            multibody_joints,
            ..
        } = &mut self.world;
        let mb = multibody_of(multibody_joints, self.chain)?;
        // `apply_displacements` adds to the coordinates, in DOF order.
        let mut displacement = [0.0; N];
        let mut velocity = [0.0; N];
        for (i, l) in links.iter().enumerate() {
            let now = mb
                .link(l.link_id)
                .map_or(0.0, |k| coordinate(k.joint().coords(), l.kind));
            displacement[l.dof] = state.q[i] - now;
            velocity[l.dof] = state.qd[i];
        }
        mb.apply_displacements(&displacement);
        mb.generalized_velocity_mut().copy_from_slice(&velocity);
        mb.forward_kinematics(bodies, false);
        mb.update_rigid_bodies(bodies, true);
        self.state = self.read_state()?;
        self.last_step = None;
        Ok(())
    }

    /// The settings the arm was built with.
    pub fn settings(&self) -> RapierSettings {
        self.settings
    }

    /// The plant-side load τ_d + τ_h.
    pub fn load(&self) -> &PlantLoad<N> {
        &self.load
    }

    /// URDF joint names in coordinate order.
    pub fn joint_names(&self) -> &[String; N] {
        &self.joint_names
    }

    /// The Rapier world, for inspection.
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// Rapier's own joint-space inertia M(q) (armature included) at the current state, in joint
    /// order.
    ///
    /// `Multibody::dof_inverse_inertia` reassembles Rapier's M with dt = 0 (no damping terms) and
    /// factorises it; M is rebuilt from that LU as P⁻¹·L·U, which is one rounding away from the
    /// assembled matrix (inverting M⁻¹ would cost a factor cond(M)). Allocates; meant for checks.
    pub fn mass_matrix(&mut self) -> Result<JointMatrixN<N>, RapierError> {
        let PhysicsWorld {
            bodies,
            multibody_joints,
            ..
        } = &mut self.world;
        let mb = multibody_of(multibody_joints, self.chain)?;
        let _ = mb.dof_inverse_inertia(bodies);
        let (p, l, u) = mb.inv_augmented_mass().clone().unpack();
        let mut m_dof = l * u;
        p.inv_permute_rows(&mut m_dof);
        Ok(JointMatrixN::from_fn(|i, j| {
            m_dof[(self.links[i].dof, self.links[j].dof)]
        }))
    }

    /// One step of `dt_s` under the commanded `tau` (N·m, held constant), with Rapier's error.
    ///
    /// τ_net = τ − (τ_d + τ_h)(t, q, q̇) is evaluated once at the start of the step and held over
    /// all substeps (zero-order hold, like the commanded torque). A non-finite τ or load is
    /// rejected before anything moves, so the arm stays usable. After
    /// [`RapierError::NonFiniteState`] [`Plant::state`] and [`Plant::time_s`] still report the last
    /// finite step, but the Rapier world holds the non-finite state: build a new arm.
    pub fn try_step(&mut self, tau: &JointVectorN<N>, dt_s: f64) -> Result<(), RapierError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(RapierError::InvalidStep {
                time_s: self.time_s,
                dt_s,
            });
        }
        let load = if self.load_is_zero {
            JointVectorN::zeros()
        } else {
            self.load.torque(self.time_s, &self.state.q, &self.state.qd)
        };
        for (source_name, v) in [("commanded torque", tau), ("plant load", &load)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(RapierError::NonFiniteTorque {
                    time_s: self.time_s,
                    source_name,
                    joint: i + 1,
                    name: self.joint_names[i].clone(),
                    value: v[i],
                });
            }
        }
        self.world.integration_parameters.dt = dt_s;
        match self.actuator {
            Actuator::Torque => self.apply_joint_forces(&(tau - load))?,
            // The load is not the motor's: it stays a body torque, outside the motor's limit.
            Actuator::Motor { torque_limits_nm } => {
                self.apply_joint_forces(&-load)?;
                // Damping 0 and stiffness 0: a rigid velocity row, so the impulse always hits its
                // bound ±max_force·h in the direction of τ.
                self.set_motors(|i| JointMotorCommand {
                    target_pos: 0.0,
                    target_vel: UNREACHABLE_MOTOR_VELOCITY.copysign(tau[i]),
                    stiffness: 0.0,
                    damping: 0.0,
                    max_force: tau[i]
                        .abs()
                        .min(torque_limits_nm.map_or(f64::INFINITY, |m| m[i])),
                })?;
            }
            Actuator::Servo(servo) => {
                self.apply_joint_forces(&-load)?;
                let (q_sp, qd_sp) = match servo.setpoint {
                    ServoSetpoint::Reference(reference) => {
                        let r = reference.sample(self.time_s + dt_s);
                        (r.q, r.qd)
                    }
                    ServoSetpoint::Controller => {
                        let (q, qd) = (&self.state.q, &self.state.qd);
                        let qdd = forward_dynamics(&self.model, q, qd, tau).map_err(|reason| {
                            RapierError::Setpoint {
                                time_s: self.time_s,
                                reason,
                            }
                        })?;
                        (q + dt_s * qd + 0.5 * dt_s * dt_s * qdd, qd + dt_s * qdd)
                    }
                };
                self.set_motors(|i| JointMotorCommand {
                    target_pos: q_sp[i],
                    target_vel: qd_sp[i],
                    stiffness: servo.stiffness_nm_per_rad[i],
                    damping: servo.damping_nm_s_per_rad[i],
                    max_force: servo.torque_limits_nm.map_or(f64::INFINITY, |m| m[i]),
                })?;
            }
        }
        let before = self.state;
        self.world.step();
        let end_s = self.time_s + dt_s;
        let state = self.read_state()?;
        for (quantity, v) in [("q", &state.q), ("qd", &state.qd)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(RapierError::NonFiniteState {
                    time_s: end_s,
                    quantity,
                    joint: i + 1,
                    name: self.joint_names[i].clone(),
                    value: v[i],
                });
            }
        }
        if let Some(limits) = &self.joint_limits {
            let h_s = dt_s / self.settings.num_solver_iterations as f64;
            for (i, [lower, upper]) in limits.iter().enumerate() {
                let band = h_s * state.qd[i].abs() + 1e-9;
                if state.q[i] >= upper - band || state.q[i] <= lower + band {
                    self.limit_steps[i] += 1;
                }
            }
        }
        self.state = state;
        self.time_s = end_s;
        self.last_step = Some(StepRecord {
            before,
            load_nm: load,
            dt_s,
        });
        Ok(())
    }

    /// Sets every joint's (force-based) motor to `command(joint index)` and turns it on.
    fn set_motors(
        &mut self,
        command: impl Fn(usize) -> JointMotorCommand,
    ) -> Result<(), RapierError> {
        let links = self.links;
        let mb = multibody_of(&mut self.world.multibody_joints, self.chain)?;
        for (i, l) in links.iter().enumerate() {
            let c = command(i);
            let axis = motor_axis(l.kind);
            let link = mb.link_mut(l.link_id).ok_or_else(missing_multibody)?;
            link.joint
                .data
                .set_motor(axis, c.target_pos, c.target_vel, c.stiffness, c.damping)
                .set_motor_max_force(axis, c.max_force);
        }
        Ok(())
    }

    /// Method (a) of rapier.md: each joint's generalized force as an equal and opposite pair on
    /// the child and parent bodies, along the joint axis in world at the current pose. For every
    /// ancestor joint the pair cancels exactly, so Rapier's Jᵀf is τ on this joint alone.
    fn apply_joint_forces(&mut self, tau: &JointVectorN<N>) -> Result<(), RapierError> {
        let PhysicsWorld {
            bodies,
            multibody_joints,
            ..
        } = &mut self.world;
        let (mb, _) = multibody_joints
            .get(self.chain)
            .ok_or_else(missing_multibody)?;
        // User forces persist across steps in Rapier: clear them first.
        for l in &self.links {
            let rb = &mut bodies[l.body];
            rb.reset_torques(false);
            rb.reset_forces(false);
        }
        for (l, tau_i) in self.links.iter().zip(tau.iter()) {
            let Some(link) = mb.link(l.link_id) else {
                return Err(missing_multibody());
            };
            let world_from_body = link.local_to_world();
            let axis_world = world_from_body.rotation * l.axis_body;
            match l.kind {
                JointKind::Revolute => {
                    let torque = axis_world * *tau_i;
                    bodies[l.body].add_torque(torque, true);
                    if let Some(p) = l.parent_body {
                        bodies[p].add_torque(-torque, true);
                    }
                }
                JointKind::Prismatic => {
                    // The pair acts at one point (the child's COM) so it has no moment.
                    let force = axis_world * *tau_i;
                    let point = world_from_body * l.com_body;
                    bodies[l.body].add_force(force, true);
                    if let Some(p) = l.parent_body {
                        bodies[p].add_force_at_point(-force, point, true);
                    }
                }
            }
        }
        Ok(())
    }

    fn read_state(&self) -> Result<ArmStateN<N>, RapierError> {
        let (mb, _) = self
            .world
            .multibody_joints
            .get(self.chain)
            .ok_or_else(missing_multibody)?;
        let qd_dof = mb.generalized_velocity();
        let mut state = ArmStateN::default();
        for (i, l) in self.links.iter().enumerate() {
            let link = mb.link(l.link_id).ok_or_else(missing_multibody)?;
            state.q[i] = coordinate(link.joint().coords(), l.kind);
            state.qd[i] = qd_dof[l.dof];
        }
        Ok(state)
    }
}

/// A world with gravity and the solver settings, and the fixed base body (step 1 of
/// [`RapierArm::new`]).
fn empty_world(desc: &ArmDescription, settings: RapierSettings) -> (PhysicsWorld, RigidBodyHandle) {
    let mut world = PhysicsWorld::new();
    let g = desc.gravity_m_s2;
    world.gravity = Vector::new(g.x, g.y, g.z);
    world.integration_parameters.num_solver_iterations = settings.num_solver_iterations;
    // No colliders, so nothing to sweep: CCD off skips its per-step fast-body checks.
    world.integration_parameters.max_ccd_substeps = 0;
    let base = world.insert_body(RigidBodyBuilder::fixed());
    (world, base)
}

/// One dynamic body per description body, with its mass properties (step 2).
fn insert_body(world: &mut PhysicsWorld, inertia: &exo_rigid::LinkInertia) -> RigidBodyHandle {
    let m = &inertia.inertia_about_com_kg_m2;
    let inertia_matrix = rapier3d_f64::math::Matrix::from_cols(
        vector(&m.column(0).into_owned()),
        vector(&m.column(1).into_owned()),
        vector(&m.column(2).into_owned()),
    );
    world.insert_body(
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .additional_mass_properties(MassProperties::with_inertia_matrix(
                vector(&inertia.com_m),
                inertia.mass_kg,
                inertia_matrix,
            )),
    )
}

/// The bodies and their joints to their parents, in description order (step 2): each joint a
/// `GenericJoint` whose free axis (X of both joint frames) is the description's axis.
fn insert_chain<const N: usize>(
    world: &mut PhysicsWorld,
    desc: &ArmDescription,
    base: RigidBodyHandle,
) -> Result<([RigidBodyHandle; N], Vec<MultibodyJointHandle>), RapierError> {
    let mut bodies = [base; N];
    let mut joints = Vec::with_capacity(N);
    for (i, b) in desc.bodies.iter().enumerate() {
        let handle = insert_body(world, &b.inertia);
        bodies[i] = handle;
        let parent = match b.parent {
            None => base,
            Some(p) if p < i => bodies[p],
            Some(p) => {
                return Err(RapierError::Build {
                    joint: b.joint.clone(),
                    reason: format!("parent body {p} does not come before body {i}"),
                })
            }
        };
        let mask = match b.kind {
            JointKind::Revolute => JointAxesMask::LOCKED_REVOLUTE_AXES,
            JointKind::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
        };
        // The joint's free axis is X of both joint frames; turn X onto the body-frame axis.
        let x_to_axis = Rotation::from_rotation_arc(Vector::X, vector(&b.axis));
        let joint = GenericJointBuilder::new(mask)
            .local_frame1(pose(&b.joint_origin) * Pose::from_rotation(x_to_axis))
            .local_frame2(Pose::from_rotation(x_to_axis));
        let Some(h) = world.insert_multibody_joint(parent, handle, joint) else {
            return Err(RapierError::Build {
                joint: b.joint.clone(),
                reason: "Rapier rejected the joint (it would close a kinematic loop)".to_owned(),
            });
        };
        joints.push(h);
    }
    Ok((bodies, joints))
}

/// The multibody's links as the hot path needs them (step 3): after the first forward kinematics
/// (the fixed root still has 6 free DOFs until then, pitfall 2), the DOF count checked, Rapier's
/// default joint damping (0.1 N·m·s/rad per DOF, pitfall 1) zeroed and the armature set per DOF.
fn configure_multibody<const N: usize>(
    world: &mut PhysicsWorld,
    desc: &ArmDescription,
    bodies: &[RigidBodyHandle; N],
    joints: &[MultibodyJointHandle],
    chain: MultibodyJointHandle,
) -> Result<[Link; N], RapierError> {
    let PhysicsWorld {
        bodies: rb_set,
        multibody_joints,
        ..
    } = world;
    let link_ids: Vec<usize> = joints
        .iter()
        .map(|h| multibody_joints.get(*h).map(|(_, id)| id))
        .collect::<Option<_>>()
        .ok_or_else(|| RapierError::Build {
            joint: "<arm>".to_owned(),
            reason: "a joint handle does not resolve to a link".to_owned(),
        })?;
    let mb = multibody_of(multibody_joints, chain)?;
    mb.forward_kinematics(rb_set, true);
    if mb.ndofs() != N {
        return Err(RapierError::Build {
            joint: "<arm>".to_owned(),
            reason: format!("expected {N} DOFs, Rapier has {}", mb.ndofs()),
        });
    }
    mb.damping_mut().fill(0.0);
    let mut links = [Link {
        body: bodies[0],
        parent_body: None,
        link_id: 0,
        dof: 0,
        kind: JointKind::Revolute,
        axis_body: Vector::X,
        com_body: Vector::ZERO,
    }; N];
    for (i, b) in desc.bodies.iter().enumerate() {
        let link = mb.link(link_ids[i]).ok_or_else(|| RapierError::Build {
            joint: b.joint.clone(),
            reason: "link missing from the multibody".to_owned(),
        })?;
        links[i] = Link {
            body: bodies[i],
            parent_body: b.parent.map(|p| bodies[p]),
            link_id: link_ids[i],
            dof: link.assembly_id(),
            kind: b.kind,
            axis_body: vector(&b.axis),
            com_body: vector(&b.inertia.com_m),
        };
        mb.armature_mut()[links[i].dof] = b.armature;
    }
    Ok(links)
}

/// The joint axis a motor drives: the one free axis of the joint.
fn motor_axis(kind: JointKind) -> JointAxis {
    match kind {
        JointKind::Revolute => JointAxis::AngX,
        JointKind::Prismatic => JointAxis::LinX,
    }
}

fn coordinate(coords: [f64; 6], kind: JointKind) -> f64 {
    match kind {
        JointKind::Revolute => coords[REVOLUTE_COORD],
        JointKind::Prismatic => coords[PRISMATIC_COORD],
    }
}

fn missing_multibody() -> RapierError {
    RapierError::Build {
        joint: "<arm>".to_owned(),
        reason: "the multibody is no longer in the world".to_owned(),
    }
}

fn multibody_of(
    set: &mut rapier3d_f64::prelude::MultibodyJointSet,
    chain: MultibodyJointHandle,
) -> Result<&mut Multibody, RapierError> {
    set.get_mut(chain)
        .map(|(mb, _)| mb)
        .ok_or_else(missing_multibody)
}

impl<const N: usize> Plant<N> for RapierArm<N> {
    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn state(&self) -> ArmStateN<N> {
        self.state
    }

    fn step(&mut self, tau: &JointVectorN<N>, dt_s: f64) -> Result<(), SimError> {
        self.try_step(tau, dt_s).map_err(SimError::from)
    }

    /// The continuous-time q̈ of the same arm from the closed-form [`RigidBodyModel`], under
    /// τ − (τ_d + τ_h). Rapier has no acceleration query consistent with its step (its
    /// `generalized_acceleration` is the last substep's linearly-implicit solve, O(h) off and stale
    /// after the step), and the two models agree to rounding (M to 1e-15), so this is the
    /// acceleration the Rapier step approximates.
    fn acceleration(&mut self, tau: &JointVectorN<N>) -> Result<JointVectorN<N>, SimError> {
        let (q, qd) = (&self.state.q, &self.state.qd);
        let net = tau - self.load.torque(self.time_s, q, qd);
        forward_dynamics(&self.model, q, qd, &net).map_err(|reason| SimError::Plant {
            time_s: self.time_s,
            reason,
        })
    }
}
