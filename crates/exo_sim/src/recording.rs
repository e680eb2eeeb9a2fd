//! What a run records: one [`Sample`] per control instant and the passive observers' estimates.

use exo_model::JointVector;

/// One recorded control instant t_k (all angles in rad, rates in rad/s, torques in N·m,
/// accelerations in rad/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// t_k (s).
    pub t_s: f64,
    /// The plant's true q (the controller measures it through the sensor model).
    pub q: JointVector,
    /// The plant's true q̇.
    pub qd: JointVector,
    /// Reference x_d.
    pub q_ref: JointVector,
    /// Reference ẋ_d.
    pub qd_ref: JointVector,
    /// True tracking error e1 = q − x_d.
    pub e1: JointVector,
    /// True velocity error e2 = q̇ − ẋ_d.
    pub e2: JointVector,
    /// Commanded (and applied) τ, held until t_{k+1}.
    pub tau: JointVector,
    /// Disturbance estimate v_o.
    pub v_o: JointVector,
    /// True lumped disturbance d: plant acceleration minus the nominal model's prediction
    /// (= −M⁻¹(τ_d + τ_h) when plant and nominal model agree, eq 3).
    pub d: JointVector,
    /// Sliding variable s.
    pub s: JointVector,
    /// Observer sliding variable s_o.
    pub s_o: JointVector,
    /// The parts of τ from the reaching term, the switching term and the disturbance compensation
    /// (N·m; zero for laws without them): where peaks and chattering come from.
    pub tau_terms: TorqueTerms,
}

/// Three parts of the NTSMC torque, each M(q) times its acceleration term (N·m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TorqueTerms {
    /// −M (n1/m1) φ(·)/· (a s^(m2/n2) + b s^(m3/n3))^(n1/m1).
    pub reach: JointVector,
    /// −M k1 sgn s, or its variant.
    pub switching: JointVector,
    /// −M v_o.
    pub observer: JointVector,
}

/// Every sample of a run, plus the estimates of the passive observers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
    /// One sample per control instant.
    pub samples: Vec<Sample>,
    /// One trace per passive observer, aligned with `samples`.
    pub passive: Vec<PassiveTrace>,
}

/// The estimates of one passive observer.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PassiveTrace {
    /// The observer's label.
    pub label: String,
    /// v_o at each sample.
    pub v_o: Vec<JointVector>,
}
