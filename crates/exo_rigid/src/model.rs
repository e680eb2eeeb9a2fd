//! Joint-space dynamics of a rigid-body tree: CRBA, RNEA and the Coriolis matrix.

use exo_model::{ArmDynamics, DynamicsTerms, JointMatrixN, JointVectorN};
use nalgebra::{
    Isometry3, Matrix3, SMatrix, SVector, Translation3, UnitQuaternion, Vector3, Vector6,
};

use crate::spatial::{self, SpatialInertia};
use crate::{ArmDescription, JointKind, RigidError};

#[derive(Debug, Clone, Copy, PartialEq)]
struct Body {
    parent: Option<usize>,
    kind: JointKind,
    /// Joint origin in the parent frame: translation, and rotation split (Rodrigues) so that
    /// origin · Rot(axis, q) = along + cos q · across + sin q · turn without a trigonometric solve.
    origin_translation: Vector3<f64>,
    origin_rotation: Matrix3<f64>,
    along: Matrix3<f64>,
    across: Matrix3<f64>,
    turn: Matrix3<f64>,
    axis: Vector3<f64>,
    mass: f64,
    com: Vector3<f64>,
    inertia_about_com: Matrix3<f64>,
    armature: f64,
}

/// The dynamics of an [`ArmDescription`] with exactly `N` movable joints.
///
/// Immutable; every method works on stack arrays of length `N`, so calls never allocate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyModel<const N: usize> {
    bodies: [Body; N],
    gravity: Vector3<f64>,
}

/// Per-body world-frame quantities at one configuration.
struct Kinematics<const N: usize> {
    /// Joint motion subspaces S_i.
    motion: [Vector6<f64>; N],
    inertia: [SpatialInertia; N],
}

impl<const N: usize> RigidBodyModel<N> {
    /// The model of `arm`; an error if it does not have `N` movable joints.
    pub fn new(arm: &ArmDescription) -> Result<Self, RigidError> {
        if arm.dof() != N {
            return Err(RigidError::JointCount {
                expected: N,
                found: arm.dof(),
            });
        }
        let bodies = std::array::from_fn(|i| {
            let b = &arm.bodies[i];
            let axis = b.axis.into_inner();
            let rotation = *b.joint_origin.rotation.to_rotation_matrix().matrix();
            let along = rotation * axis * axis.transpose();
            Body {
                parent: b.parent,
                kind: b.kind,
                origin_translation: b.joint_origin.translation.vector,
                origin_rotation: rotation,
                along,
                across: rotation - along,
                turn: rotation * axis.cross_matrix(),
                axis,
                mass: b.inertia.mass_kg,
                com: b.inertia.com_m,
                inertia_about_com: b.inertia.inertia_about_com_kg_m2,
                armature: b.armature,
            }
        });
        Ok(Self {
            bodies,
            gravity: arm.gravity_m_s2,
        })
    }

    /// The same arm with every armature set to zero (the bare links).
    pub fn without_armature(mut self) -> Self {
        for b in &mut self.bodies {
            b.armature = 0.0;
        }
        self
    }

    /// Armature per joint.
    pub fn armature(&self) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.bodies[i].armature)
    }

    /// Rotation and position of every body frame in the world at `q`.
    fn frames(&self, q: &SVector<f64, N>) -> [(Matrix3<f64>, Vector3<f64>); N] {
        let mut frames = [(Matrix3::identity(), Vector3::zeros()); N];
        for (i, b) in self.bodies.iter().enumerate() {
            let (parent_rotation, parent_position) = b
                .parent
                .map_or((Matrix3::identity(), Vector3::zeros()), |p| frames[p]);
            let (local_rotation, local_position) = match b.kind {
                JointKind::Revolute => {
                    let (sin, cos) = q[i].sin_cos();
                    (
                        b.along + b.across * cos + b.turn * sin,
                        b.origin_translation,
                    )
                }
                JointKind::Prismatic => (
                    b.origin_rotation,
                    b.origin_translation + b.origin_rotation * b.axis * q[i],
                ),
            };
            frames[i] = (
                parent_rotation * local_rotation,
                parent_position + parent_rotation * local_position,
            );
        }
        frames
    }

    /// Pose of every body frame in the world at `q`.
    pub fn body_poses(&self, q: &SVector<f64, N>) -> [Isometry3<f64>; N] {
        self.frames(q).map(|(rotation, position)| {
            Isometry3::from_parts(
                Translation3::from(position),
                UnitQuaternion::from_matrix(&rotation),
            )
        })
    }

    fn kinematics(&self, q: &SVector<f64, N>) -> Kinematics<N> {
        let frames = self.frames(q);
        let mut k = Kinematics {
            motion: [Vector6::zeros(); N],
            inertia: [SpatialInertia::ZERO; N],
        };
        for (i, b) in self.bodies.iter().enumerate() {
            let (rotation, position) = &frames[i];
            let axis = rotation * b.axis;
            k.motion[i] = match b.kind {
                JointKind::Revolute => spatial::rotation_about(&axis, position),
                JointKind::Prismatic => spatial::translation_along(&axis),
            };
            let com = position + rotation * b.com;
            let about_com = rotation * b.inertia_about_com * rotation.transpose();
            k.inertia[i] = SpatialInertia::new(b.mass, &com, &about_com);
        }
        k
    }

    /// Body velocities V_i = V_parent + S_i q̇_i.
    fn velocities(&self, k: &Kinematics<N>, qd: &SVector<f64, N>) -> [Vector6<f64>; N] {
        let mut v = [Vector6::zeros(); N];
        for (i, b) in self.bodies.iter().enumerate() {
            v[i] = b.parent.map_or(Vector6::zeros(), |p| v[p]) + k.motion[i] * qd[i];
        }
        v
    }

    /// Recursive Newton–Euler: τ = M q̈ + C q̇ + (G if `with_gravity`).
    fn newton_euler(
        &self,
        k: &Kinematics<N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        with_gravity: bool,
    ) -> SVector<f64, N> {
        // Gravity as an upward acceleration of the base.
        let base = if with_gravity {
            Vector6::new(
                0.0,
                0.0,
                0.0,
                -self.gravity.x,
                -self.gravity.y,
                -self.gravity.z,
            )
        } else {
            Vector6::zeros()
        };
        let v = self.velocities(k, qd);
        let mut force = [Vector6::zeros(); N];
        let mut acc = [Vector6::zeros(); N];
        for (i, b) in self.bodies.iter().enumerate() {
            let parent_acc = b.parent.map_or(base, |p| acc[p]);
            acc[i] = parent_acc
                + k.motion[i] * qdd[i]
                + spatial::cross_motion(&v[i], &k.motion[i]) * qd[i];
            force[i] = k.inertia[i].apply(&acc[i])
                + spatial::cross_force(&v[i], &k.inertia[i].apply(&v[i]));
        }
        let mut tau = SVector::zeros();
        for i in (0..N).rev() {
            tau[i] = k.motion[i].dot(&force[i]) + self.bodies[i].armature * qdd[i];
            if let Some(p) = self.bodies[i].parent {
                let f = force[i];
                force[p] += f;
            }
        }
        tau
    }

    /// Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + G(q) (N·m).
    pub fn inverse_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.newton_euler(&self.kinematics(q), qd, qdd, true)
    }

    /// Composite bodies: the inertia of each body and everything it carries.
    fn composites(&self, k: &Kinematics<N>) -> [SpatialInertia; N] {
        let mut composite = k.inertia;
        for i in (0..N).rev() {
            if let Some(p) = self.bodies[i].parent {
                let c = composite[i];
                composite[p] += c;
            }
        }
        composite
    }

    /// Composite-rigid-body algorithm.
    fn crba(&self, k: &Kinematics<N>) -> SMatrix<f64, N, N> {
        let composite = self.composites(k);
        let mut m = SMatrix::zeros();
        for i in 0..N {
            let f = composite[i].apply(&k.motion[i]);
            m[(i, i)] = k.motion[i].dot(&f) + self.bodies[i].armature;
            let mut j = self.bodies[i].parent;
            while let Some(a) = j {
                m[(i, a)] = k.motion[a].dot(&f);
                m[(a, i)] = m[(i, a)];
                j = self.bodies[a].parent;
            }
        }
        m
    }

    /// Inertia matrix M(q), armature on the diagonal (kg·m²).
    pub fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.crba(&self.kinematics(q))
    }

    /// Gravity torque G(q) (N·m).
    pub fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        self.newton_euler(
            &self.kinematics(q),
            &SVector::zeros(),
            &SVector::zeros(),
            true,
        )
    }

    /// Velocity torque C(q, q̇) q̇ (N·m).
    pub fn velocity_torque(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.newton_euler(&self.kinematics(q), qd, &SVector::zeros(), false)
    }

    /// The Coriolis matrix C(q, q̇) of Christoffel type: C q̇ is the velocity torque and Ṁ − 2C is
    /// skew-symmetric (kg·m²/s).
    ///
    /// C = Σ_b J_bᵀ (I_b J̇_b + B_b J_b), B_b the Niemeyer–Slotine block, assembled from subtree sums.
    pub fn coriolis_matrix(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let k = self.kinematics(q);
        let v = self.velocities(&k, qd);
        // Subtree sums of I (as 6×6) and of B.
        let mut inertia = [nalgebra::Matrix6::zeros(); N];
        let mut block = [nalgebra::Matrix6::zeros(); N];
        for i in 0..N {
            inertia[i] = k.inertia[i].matrix();
            block[i] = spatial::coriolis_block(&k.inertia[i], &v[i]);
        }
        for i in (0..N).rev() {
            if let Some(p) = self.bodies[i].parent {
                let (ii, bi) = (inertia[i], block[i]);
                inertia[p] += ii;
                block[p] += bi;
            }
        }
        let motion_rate: [Vector6<f64>; N] =
            std::array::from_fn(|i| spatial::cross_motion(&v[i], &k.motion[i]));
        let mut c = SMatrix::zeros();
        // Only pairs on one root path couple; the deeper body's subtree carries both.
        for deep in 0..N {
            let mut ancestor = Some(deep);
            while let Some(a) = ancestor {
                let (sa, sd) = (&k.motion[a], &k.motion[deep]);
                c[(deep, a)] = sd.dot(&(inertia[deep] * motion_rate[a] + block[deep] * sa));
                c[(a, deep)] = sa.dot(&(inertia[deep] * motion_rate[deep] + block[deep] * sd));
                ancestor = self.bodies[a].parent;
            }
        }
        c
    }

    /// Kinetic energy ½ q̇ᵀ M q̇, armature included (J).
    pub fn kinetic_energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(q) * qd))
    }

    /// Gravitational potential energy (J, zero with every COM at the world origin height).
    pub fn potential_energy(&self, q: &SVector<f64, N>) -> f64 {
        let k = self.kinematics(q);
        k.inertia
            .iter()
            .map(|i| i.potential_energy(&self.gravity))
            .sum()
    }
}

impl<const N: usize> ArmDynamics<N> for RigidBodyModel<N> {
    fn mass_matrix(&self, q: &JointVectorN<N>) -> JointMatrixN<N> {
        RigidBodyModel::mass_matrix(self, q)
    }

    fn coriolis_matrix(&self, q: &JointVectorN<N>, qd: &JointVectorN<N>) -> JointMatrixN<N> {
        RigidBodyModel::coriolis_matrix(self, q, qd)
    }

    fn gravity(&self, q: &JointVectorN<N>) -> JointVectorN<N> {
        RigidBodyModel::gravity(self, q)
    }

    fn velocity_torque(&self, q: &JointVectorN<N>, qd: &JointVectorN<N>) -> JointVectorN<N> {
        RigidBodyModel::velocity_torque(self, q, qd)
    }

    /// One kinematics pass for all three terms.
    fn terms(&self, q: &JointVectorN<N>, qd: &JointVectorN<N>) -> DynamicsTerms<N> {
        let k = self.kinematics(q);
        let zero = JointVectorN::<N>::zeros();
        DynamicsTerms {
            mass: self.crba(&k),
            velocity_torque: self.newton_euler(&k, qd, &zero, false),
            gravity: self.newton_euler(&k, &zero, &zero, true),
        }
    }
}
