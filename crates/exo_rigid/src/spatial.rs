//! Spatial vectors (angular; linear) in the world frame, linear parts taken at the world origin
//! (Featherstone, "Rigid Body Dynamics Algorithms", ch. 2).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

fn angular(x: &Vector6<f64>) -> Vector3<f64> {
    x.fixed_rows::<3>(0).into_owned()
}

fn linear(x: &Vector6<f64>) -> Vector3<f64> {
    x.fixed_rows::<3>(3).into_owned()
}

fn join(angular: Vector3<f64>, linear: Vector3<f64>) -> Vector6<f64> {
    Vector6::new(
        angular.x, angular.y, angular.z, linear.x, linear.y, linear.z,
    )
}

fn blocks(a: Matrix3<f64>, b: Matrix3<f64>, c: Matrix3<f64>, d: Matrix3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&b);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&c);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&d);
    m
}

/// Motion of a rotation about the unit axis `a` through the point `p`.
pub(crate) fn rotation_about(a: &Vector3<f64>, p: &Vector3<f64>) -> Vector6<f64> {
    join(*a, p.cross(a))
}

/// Motion of a translation along `a`.
pub(crate) fn translation_along(a: &Vector3<f64>) -> Vector6<f64> {
    join(Vector3::zeros(), *a)
}

/// m × n: the rate of change of motion `n` carried by a body moving with `m`.
pub(crate) fn cross_motion(m: &Vector6<f64>, n: &Vector6<f64>) -> Vector6<f64> {
    let (w, v) = (angular(m), linear(m));
    let (wn, vn) = (angular(n), linear(n));
    join(w.cross(&wn), w.cross(&vn) + v.cross(&wn))
}

/// m ×* f: the rate of change of force `f` carried by a body moving with `m`.
pub(crate) fn cross_force(m: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (w, v) = (angular(m), linear(m));
    let (n, f) = (angular(f), linear(f));
    join(w.cross(&n) + v.cross(&f), w.cross(&f))
}

/// The matrix of `x ↦ m × x`.
pub(crate) fn motion_cross_matrix(m: &Vector6<f64>) -> Matrix6<f64> {
    let (w, v) = (angular(m).cross_matrix(), linear(m).cross_matrix());
    blocks(w, Matrix3::zeros(), v, w)
}

/// The matrix of `x ↦ m ×* x` (= −(m×)ᵀ).
pub(crate) fn force_cross_matrix(m: &Vector6<f64>) -> Matrix6<f64> {
    let (w, v) = (angular(m).cross_matrix(), linear(m).cross_matrix());
    blocks(w, v, Matrix3::zeros(), w)
}

/// The matrix of `x ↦ x ×* f` for a force `f` (skew-symmetric).
pub(crate) fn force_bar_matrix(f: &Vector6<f64>) -> Matrix6<f64> {
    let (n, f) = (-angular(f).cross_matrix(), -linear(f).cross_matrix());
    blocks(n, f, f, Matrix3::zeros())
}

/// A rigid body's spatial inertia about the world origin, world axes: mass m, first moment h = m c,
/// rotational inertia about the origin. Sums of these are composite bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SpatialInertia {
    mass: f64,
    first_moment: Vector3<f64>,
    about_origin: Matrix3<f64>,
}

impl SpatialInertia {
    pub(crate) const ZERO: Self = Self {
        mass: 0.0,
        first_moment: Vector3::new(0.0, 0.0, 0.0),
        about_origin: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// From the mass, the world COM and the world-axes inertia about the COM (parallel axes).
    pub(crate) fn new(mass: f64, com: &Vector3<f64>, about_com: &Matrix3<f64>) -> Self {
        let shift = (Matrix3::identity() * com.norm_squared() - com * com.transpose()) * mass;
        Self {
            mass,
            first_moment: com * mass,
            about_origin: about_com + shift,
        }
    }

    /// Momentum of a body moving with `v`.
    pub(crate) fn apply(&self, v: &Vector6<f64>) -> Vector6<f64> {
        let (w, lin) = (angular(v), linear(v));
        join(
            self.about_origin * w + self.first_moment.cross(&lin),
            lin * self.mass - self.first_moment.cross(&w),
        )
    }

    /// The 6×6 matrix of [`Self::apply`].
    pub(crate) fn matrix(&self) -> Matrix6<f64> {
        let h = self.first_moment.cross_matrix();
        blocks(
            self.about_origin,
            h,
            h.transpose(),
            Matrix3::identity() * self.mass,
        )
    }

    /// Mechanical potential energy in gravity `g` (J, zero at the origin).
    pub(crate) fn potential_energy(&self, g: &Vector3<f64>) -> f64 {
        -g.dot(&self.first_moment)
    }
}

impl std::ops::AddAssign for SpatialInertia {
    fn add_assign(&mut self, rhs: Self) {
        self.mass += rhs.mass;
        self.first_moment += rhs.first_moment;
        self.about_origin += rhs.about_origin;
    }
}

/// Niemeyer–Slotine's B(I, V) with B V = V ×* I V and B + Bᵀ = İ, so that a Coriolis matrix
/// assembled from it makes Ṁ − 2C skew (and equals the Christoffel one).
pub(crate) fn coriolis_block(inertia: &SpatialInertia, v: &Vector6<f64>) -> Matrix6<f64> {
    let i = inertia.matrix();
    (force_cross_matrix(v) * i + force_bar_matrix(&inertia.apply(v)) - i * motion_cross_matrix(v))
        * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> (SpatialInertia, Vector6<f64>, Vector6<f64>) {
        let inertia = SpatialInertia::new(
            2.5,
            &Vector3::new(0.3, -0.2, 0.7),
            &Matrix3::new(0.4, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.5),
        );
        let v = Vector6::new(0.3, -1.2, 0.8, 0.5, 0.1, -0.7);
        let x = Vector6::new(-0.4, 0.9, 0.2, -1.1, 0.6, 0.3);
        (inertia, v, x)
    }

    #[test]
    fn matrices_agree_with_the_products() {
        let (inertia, v, x) = sample();
        let f = inertia.apply(&x);
        assert!((motion_cross_matrix(&v) * x - cross_motion(&v, &x)).amax() < 1e-15);
        assert!((force_cross_matrix(&v) * f - cross_force(&v, &f)).amax() < 1e-15);
        assert!((force_bar_matrix(&f) * v - cross_force(&v, &f)).amax() < 1e-15);
        assert!((inertia.matrix() * x - f).amax() < 1e-15);
        assert!((force_cross_matrix(&v) + motion_cross_matrix(&v).transpose()).amax() == 0.0);
    }

    #[test]
    fn coriolis_block_is_a_factorisation_of_the_gyroscopic_force() {
        let (inertia, v, _) = sample();
        let b = coriolis_block(&inertia, &v);
        let gyroscopic = cross_force(&v, &inertia.apply(&v));
        assert!((b * v - gyroscopic).amax() < 1e-14);
        // İ = V×* I − I V× for a body moving with V.
        let i = inertia.matrix();
        let inertia_rate = force_cross_matrix(&v) * i - i * motion_cross_matrix(&v);
        assert!((b + b.transpose() - inertia_rate).amax() < 1e-14);
    }
}
