//! Physical validity of mass properties, and welding two bodies into one.

use nalgebra::{Isometry3, Matrix3, SymmetricEigen};

use crate::LinkInertia;

/// Relative slack of the triangle inequality: catalogue inertias are often printed at its edge
/// (a thin rod or disc has I_x + I_y = I_z exactly).
const TRIANGLE_SLACK: f64 = 1e-9;

impl LinkInertia {
    /// `Err(rule)` unless the mass is positive and the inertia tensor is one a rigid body can have:
    /// finite, symmetric, positive definite, and its principal moments obey the triangle inequality
    /// (each at most the sum of the other two).
    pub fn check_physical(&self) -> Result<(), String> {
        if !(self.mass_kg.is_finite() && self.mass_kg > 0.0) {
            return Err(format!(
                "mass must be positive and finite, found {}",
                self.mass_kg
            ));
        }
        if !self.com_m.iter().all(|x| x.is_finite()) {
            return Err(format!(
                "centre of mass must be finite, found {:?}",
                self.com_m.as_slice()
            ));
        }
        let i = &self.inertia_about_com_kg_m2;
        if !i.iter().all(|x| x.is_finite()) {
            return Err("inertia tensor must be finite".to_owned());
        }
        let scale = i.amax().max(f64::MIN_POSITIVE);
        if (i - i.transpose()).amax() > 1e-12 * scale {
            return Err("inertia tensor must be symmetric".to_owned());
        }
        let mut moments = SymmetricEigen::new(*i).eigenvalues;
        moments.as_mut_slice().sort_by(f64::total_cmp);
        let [a, b, c] = [moments[0], moments[1], moments[2]];
        if a <= 0.0 {
            return Err(format!(
                "inertia tensor must be positive definite, principal moments are {a:e}, {b:e}, {c:e} kg m^2"
            ));
        }
        if c > (a + b) * (1.0 + TRIANGLE_SLACK) {
            return Err(format!(
                "principal moments must obey the triangle inequality, {c:e} > {a:e} + {b:e} kg m^2"
            ));
        }
        Ok(())
    }

    /// `Some(self)` unless the body is massless (mass and inertia exactly zero), which URDF allows
    /// for frames welded to a real link.
    pub(crate) fn non_empty(self) -> Option<Self> {
        (self.mass_kg != 0.0 || self.inertia_about_com_kg_m2 != Matrix3::zeros()).then_some(self)
    }

    /// `other`, given in a frame at pose `other_pose` of this body's frame, welded to this body.
    pub(crate) fn welded(&self, other: &LinkInertia, other_pose: &Isometry3<f64>) -> LinkInertia {
        let rotation = other_pose.rotation.to_rotation_matrix();
        let other_com = other_pose * nalgebra::Point3::from(other.com_m);
        let other_inertia = rotation * other.inertia_about_com_kg_m2 * rotation.transpose();
        let mass = self.mass_kg + other.mass_kg;
        let com = (self.com_m * self.mass_kg + other_com.coords * other.mass_kg) / mass;
        // Parallel-axis theorem: each part's tensor moved from its own COM to the common one.
        let shifted = |inertia: Matrix3<f64>, m: f64, d: nalgebra::Vector3<f64>| {
            inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
        };
        LinkInertia {
            mass_kg: mass,
            com_m: com,
            inertia_about_com_kg_m2: shifted(
                self.inertia_about_com_kg_m2,
                self.mass_kg,
                self.com_m - com,
            ) + shifted(
                other_inertia,
                other.mass_kg,
                other_com.coords - com,
            ),
        }
    }
}
