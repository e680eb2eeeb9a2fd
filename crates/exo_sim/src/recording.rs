//! What a run records: one [`Sample<N>`] per control instant and the passive observers' estimates.

use exo_model::JointVectorN;

/// One recorded control instant t_k (all angles in rad, rates in rad/s, torques in N·m,
/// accelerations in rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const N: usize = 5> {
    /// t_k (s).
    pub t_s: f64,
    /// The plant's true q (the controller measures it through the sensor model).
    pub q: JointVectorN<N>,
    /// The plant's true q̇.
    pub qd: JointVectorN<N>,
    /// Reference x_d.
    pub q_ref: JointVectorN<N>,
    /// Reference ẋ_d.
    pub qd_ref: JointVectorN<N>,
    /// True tracking error e1 = q − x_d.
    pub e1: JointVectorN<N>,
    /// True velocity error e2 = q̇ − ẋ_d.
    pub e2: JointVectorN<N>,
    /// Commanded (and applied) τ, held until t_{k+1}.
    pub tau: JointVectorN<N>,
    /// Disturbance estimate v_o.
    pub v_o: JointVectorN<N>,
    /// True lumped disturbance d: plant acceleration minus the nominal model's prediction
    /// (= −M⁻¹(τ_d + τ_h) when plant and nominal model agree, eq 3).
    pub d: JointVectorN<N>,
    /// Sliding variable s.
    pub s: JointVectorN<N>,
    /// Observer sliding variable s_o.
    pub s_o: JointVectorN<N>,
    /// The parts of τ from the reaching term, the switching term and the disturbance compensation
    /// (N·m; zero for laws without them): where peaks and chattering come from.
    pub tau_terms: TorqueTerms<N>,
}

/// Three parts of the NTSMC torque, each M(q) times its acceleration term (N·m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueTerms<const N: usize = 5> {
    /// −M (n1/m1) φ(·)/· (a s^(m2/n2) + b s^(m3/n3))^(n1/m1).
    pub reach: JointVectorN<N>,
    /// −M k1 sgn s, or its variant.
    pub switching: JointVectorN<N>,
    /// −M v_o.
    pub observer: JointVectorN<N>,
}

/// Every sample of a run, plus the estimates of the passive observers.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording<const N: usize = 5> {
    /// One sample per control instant.
    pub samples: Vec<Sample<N>>,
    /// One trace per passive observer, aligned with `samples`.
    pub passive: Vec<PassiveTrace<N>>,
}

/// The estimates of one passive observer.
#[derive(Debug, Clone, PartialEq)]
pub struct PassiveTrace<const N: usize = 5> {
    /// The observer's label.
    pub label: String,
    /// v_o at each sample.
    pub v_o: Vec<JointVectorN<N>>,
}

// By hand: nalgebra's `Default` needs `[[f64; N]; 1]: Default`, which a generic `N` lacks.
impl<const N: usize> Default for TorqueTerms<N> {
    fn default() -> Self {
        let zero = JointVectorN::<N>::zeros();
        Self {
            reach: zero,
            switching: zero,
            observer: zero,
        }
    }
}

impl<const N: usize> Default for Sample<N> {
    fn default() -> Self {
        let zero = JointVectorN::<N>::zeros();
        Self {
            t_s: 0.0,
            q: zero,
            qd: zero,
            q_ref: zero,
            qd_ref: zero,
            e1: zero,
            e2: zero,
            tau: zero,
            v_o: zero,
            d: zero,
            s: zero,
            s_o: zero,
            tau_terms: TorqueTerms::default(),
        }
    }
}

impl<const N: usize> Default for Recording<N> {
    fn default() -> Self {
        Self {
            samples: Vec::new(),
            passive: Vec::new(),
        }
    }
}

impl<const N: usize> Default for PassiveTrace<N> {
    fn default() -> Self {
        Self {
            label: String::new(),
            v_o: Vec::new(),
        }
    }
}
