//! The 5-DOF arm as a [Rapier](https://rapier.rs) reduced-coordinate multibody (`rapier3d-f64`
//! 0.36), driven through [`exo_sim::Plant`] like the analytic plant.
//!
//! ```text
//!   ArmDescription ──► RapierArm::new ──► PhysicsWorld: fixed base + 5 dynamic link bodies,
//!   (exo_rigid)          │                 multibody joints, no colliders (CCD off), damping 0, armature
//!                        └──► RigidBodyModel<5> (same description; used by `acceleration`)
//!
//!   step(τ, dt):  τ_load = (τ_d + τ_h)(t_k, q_k, q̇_k)       evaluated once: zero-order hold
//!                 torque: ±(τ − τ_load)_i·axis_i as body torques on child / parent link
//!                 motor:  −τ_load as body torques; joint motor i delivers τ_i (≤ its limit)
//!                 servo:  −τ_load as body torques; joint motor i tracks (q_sp, q̇_sp)
//!                 world.step(), read q, q̇
//! ```
//!
//! Principal items: [`RapierArm`] (the plant), [`RapierSettings`] (substeps; serde, so it can sit
//! in a scenario file), [`Actuator`] (torque, motor or servo; [`scenario_actuator`] maps a
//! scenario's `[rapier]` table onto it) and [`RapierError`].
//!
//! # How torques reach the joints
//! Rapier has no generalized-force input for a multibody, so each joint torque is applied as an
//! equal and opposite pair of body torques along the joint axis (in world, at the pose at the start
//! of the step): `+τ·a` on the child link and `−τ·a` on the parent link (dropped for the fixed
//! base). Rapier maps body wrenches through the link Jacobians, Jᵀf; the pair cancels for every
//! ancestor joint, so the generalized force is exactly τ on that joint (`shared/design/rapier.md`
//! method (a)). A prismatic joint gets a force pair acting at one point instead.
//!
//! # Actuators
//! [`Actuator::Torque`] is the path above, exact, and the reference. The other two drive each
//! joint's Rapier motor (`MotorModel::ForceBased`, so gains and forces are N·m), a PGS row on the
//! joint's DOF whose impulse Rapier bounds by max_force·h per substep; the load τ_d + τ_h stays a
//! body torque, outside any motor limit.
//! - [`Actuator::Motor`] (rapier.md method (b)): a velocity motor with the target
//!   ±[`UNREACHABLE_MOTOR_VELOCITY`] in the direction of τ, no stiffness or damping and
//!   max_force = min(|τ|, limit), so the row always ends on its bound and the joint gets exactly
//!   that. It goes through the plain M where the rest of the dynamics uses Rapier's implicit M, so
//!   it is less accurate than the torque path: open loop over 1 s, 1.84× the error against RK4
//!   (both arm files, iters 1 and 4); in the closed loop the two differ by 0.07–2·h rad (h =
//!   dt / iterations), first order (`tests/actuators.rs`).
//! - [`Actuator::Servo`]: a position/velocity servo f = k_p (q_sp − q) + k_d (q̇_sp − q̇), capped at
//!   the limit, on the reference ([`ServoSetpoint::Reference`], a baseline: τ is ignored) or on the
//!   state τ would reach at the end of the step ([`ServoSetpoint::Controller`]); the latter
//!   realises τ only when k_d·T ≫ M.
//!
//! Rapier 0.36 does not write multibody motor impulses back (checked: `motor_impulses` reads 0);
//! [`RapierArm::applied_torque_estimate_nm`] infers what the joints received from the motion.
//!
//! # Joint limits
//! Off by default in every mode, as in the analytic plants (4.1's reference leaves the PUMA range
//! of joints 2 and 3). With [`RapierArm::with_joint_limits`] (or `[rapier] joint_limits_rad`):
//! - `torque`: Rapier's one-sided limit row stops the joint once it has passed the limit (soft: it
//!   overshoots by ~1e-8 rad) and pushes it back;
//! - `motor` and `servo`: the same row, and Rapier clamps the motor's target velocity to
//!   [(lower − q)/h, (upper − q)/h]: the motor brakes so as to land on the limit within a substep
//!   and then delivers only what holds the joint there, not |τ|.
//!
//! [`RapierArm::limit_steps`] counts the steps that ended at a limit, so the clamp is never silent.
//!
//! # Integrator
//! One [`exo_sim::Plant::step`] of `dt` is `num_solver_iterations` substeps of
//! h = dt / iterations, each: `v += h·a(q, v)` with `a` from a linearly-implicit solve
//! (M + h·∂(Coriolis, gyroscopic)/∂v), then `q += h·v` and forward kinematics. That is
//! semi-implicit (symplectic-style) Euler: **first order in h** and slightly dissipative, where the analytic
//! plant ([`exo_sim::AnalyticPlant`]) is classical RK4 on the same equations. The load and the
//! commanded torque are held over the whole step, the torque's world direction too, which costs
//! O((ω·dt)²).
//!
//! # What differs from the analytic plant
//! - The model is the same: Rapier's M(q) agrees with [`exo_rigid::RigidBodyModel`] to 5e-15
//!   relative (armature on the diagonal, no rotor gyroscopics); gravity and Coriolis come from
//!   Rapier's own Jacobians and agree through the one-step test.
//! - Trajectories differ by the integrator: max |Δq| over 5 s of PD tracking is 0.07–2.4·h rad
//!   (h in s) depending on the arm and start, halving with h.
//! - Energy in free swing decays by O(h) and oscillates by O(h) about its trend.
//! - [`exo_sim::Plant::acceleration`] returns the continuous-time q̈ of the closed-form model, not
//!   something Rapier computed: Rapier has no acceleration query consistent with its step.
//! - Rapier allocates on every step: 5 + 4·iterations allocations (LU factorisations, solver
//!   buffers, its modified-bodies list), more while its energy guard is on. This crate's own code
//!   on the step path allocates nothing itself.
//! - Joint limits are not enforced unless asked for (see above); the analytic plant has none.

mod actuator;
mod arm;
mod error;

pub use actuator::{
    scenario_actuator, Actuator, RapierSettings, ServoSetpoint, ServoSettings,
    UNREACHABLE_MOTOR_VELOCITY,
};
pub use arm::RapierArm;
pub use error::RapierError;
