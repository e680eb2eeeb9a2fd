//! The 5-DOF arm as a [Rapier](https://rapier.rs) reduced-coordinate multibody (`rapier3d-f64`
//! 0.36), driven through [`exo_sim::Plant`] like the analytic plant.
//!
//! ```text
//!   ArmDescription ──► RapierArm::new ──► PhysicsWorld: fixed base + 5 dynamic link bodies,
//!   (exo_rigid)          │                 multibody joints, no colliders, damping 0, armature
//!                        └──► RigidBodyModel<5> (same description; used by `acceleration`)
//!
//!   step(τ, dt):  τ_net = τ − (τ_d + τ_h)(t_k, q_k, q̇_k)    evaluated once: zero-order hold
//!                 ±τ_net,i·axis_i as body torques on child / parent link, world.step(), read q, q̇
//! ```
//!
//! Principal items: [`RapierArm`] (the plant), [`RapierSettings`] (substeps; serde, so it can sit
//! in a scenario file) and [`RapierError`].
//!
//! # How torques reach the joints
//! Rapier has no generalized-force input for a multibody, so each joint torque is applied as an
//! equal and opposite pair of body torques along the joint axis (in world, at the pose at the start
//! of the step): `+τ·a` on the child link and `−τ·a` on the parent link (dropped for the fixed
//! base). Rapier maps body wrenches through the link Jacobians, Jᵀf; the pair cancels for every
//! ancestor joint, so the generalized force is exactly τ on that joint (`shared/design/rapier.md`
//! method (a)). A prismatic joint gets a force pair acting at one point instead.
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
//! - Joint limits are not enforced, as in the analytic plant.

mod actuator;
mod arm;
mod error;

pub use actuator::{
    scenario_actuator, Actuator, ServoSetpoint, ServoSettings, UNREACHABLE_MOTOR_VELOCITY,
};
pub use arm::{RapierArm, RapierSettings};
pub use error::RapierError;
