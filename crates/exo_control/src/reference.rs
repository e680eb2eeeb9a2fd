//! Desired joint trajectories.

use exo_model::per_joint::PerJoint;
#[cfg(test)]
use exo_model::N_JOINTS;
use exo_model::{ArmStateN, JointVectorN};
use serde::Deserialize;

/// The desired position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample<const N: usize = 5> {
    /// x_d (rad).
    pub q: JointVectorN<N>,
    /// ẋ_d (rad/s).
    pub qd: JointVectorN<N>,
    /// ẍ_d (rad/s²).
    pub qdd: JointVectorN<N>,
}

impl<const N: usize> Default for ReferenceSample<N> {
    fn default() -> Self {
        Self {
            q: JointVectorN::<N>::zeros(),
            qd: JointVectorN::<N>::zeros(),
            qdd: JointVectorN::<N>::zeros(),
        }
    }
}

/// The parameters of the paper's form x_d,i(t) = offset + A sin(ω t + i φ), i = 1..N (one number
/// each, the same formula for any joint count N); [`SinusoidReference`] evaluates them, and can
/// give joints amplitudes, offsets and phases of their own.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidParameters {
    /// A (rad).
    pub amplitude_rad: f64,
    /// ω (rad/s).
    pub angular_frequency_rad_per_s: f64,
    /// φ: phase added per joint index (rad).
    pub phase_step_rad: f64,
    /// Constant offset (rad).
    #[serde(default)]
    pub offset_rad: f64,
}

impl SinusoidParameters {
    /// The paper's section 4: A = 1, ω = 1, φ = π/5, offset 0.
    pub fn paper() -> Self {
        Self {
            amplitude_rad: 1.0,
            angular_frequency_rad_per_s: 1.0,
            phase_step_rad: std::f64::consts::PI / 5.0,
            offset_rad: 0.0,
        }
    }
}

/// The reference's phases: the paper's form, joint i at i φ, or one phase per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phases<const N: usize> {
    /// Joint i at i φ (i = 1..N), reached by rotating through (sin φ, cos φ) joint by joint (the
    /// paper's form and its bits: the numpy comparison of docs/performance.md computes it so).
    Step {
        phase_step_rad: f64,
        /// (sin φ, cos φ).
        sin_cos: (f64, f64),
    },
    /// Joint i at φ_i: (sin ωt, cos ωt) rotated through (sin φ_i, cos φ_i).
    Each {
        phase_rad: [f64; N],
        /// (sin φ_i, cos φ_i).
        sin_cos: [(f64, f64); N],
    },
}

/// x_d,i(t) = o_i + A_i sin(ω t + φ_i), i = 1..N, where by default (the paper's form) every joint
/// has the same amplitude A and offset o and φ_i = i φ; section 4 uses A = 1, ω = 1, φ = π/5,
/// o = 0.
///
/// Deserialises from a scenario's `[reference]` table: `amplitude_rad` and `offset_rad` (default
/// 0) each one number (every joint) or a list of N; `angular_frequency_rad_per_s`; and either
/// `phase_step_rad` (φ_i = i φ) or `phase_rad` (a list of N phases φ_i). Lists of another length
/// are refused at parse time. The fields are private so that the rotations, computed once here
/// instead of at every sample, cannot go stale.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(try_from = "ReferenceTable<N>")]
pub struct SinusoidReference<const N: usize = 5> {
    /// The one-number form it was made from, when no joint has a value of its own.
    uniform: Option<SinusoidParameters>,
    amplitude_rad: [f64; N],
    angular_frequency_rad_per_s: f64,
    offset_rad: [f64; N],
    phases: Phases<N>,
}

/// The `[reference]` table as a scenario writes it ([`SinusoidReference`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceTable<const N: usize> {
    /// A (rad): one number or one per joint.
    pub amplitude_rad: PerJoint<N>,
    /// ω (rad/s).
    pub angular_frequency_rad_per_s: f64,
    /// φ: phase added per joint index (rad); joint i's phase is i φ.
    #[serde(default)]
    pub phase_step_rad: Option<f64>,
    /// φ_i: each joint's phase (rad), instead of `phase_step_rad`.
    #[serde(default, deserialize_with = "exo_model::per_joint::deserialize_option")]
    pub phase_rad: Option<[f64; N]>,
    /// o (rad): one number or one per joint; 0 by default.
    #[serde(default)]
    pub offset_rad: Option<PerJoint<N>>,
}

impl<const N: usize> TryFrom<ReferenceTable<N>> for SinusoidReference<N> {
    type Error = String;

    fn try_from(table: ReferenceTable<N>) -> Result<Self, String> {
        let phase_step_rad = match (table.phase_step_rad, table.phase_rad) {
            (Some(step), None) => step,
            // Any φ: the per-joint phases replace it.
            (None, Some(_)) => 0.0,
            (Some(_), Some(_)) => {
                return Err(
                    "`phase_step_rad` and `phase_rad` both given: joint i's phase is \
                            either i phase_step_rad or phase_rad[i], not both"
                        .to_owned(),
                )
            }
            (None, None) => {
                return Err("missing `phase_step_rad` (joint i at i φ) or `phase_rad` \
                            (one phase per joint)"
                    .to_owned())
            }
        };
        let offset = table.offset_rad.unwrap_or(PerJoint::All(0.0));
        let mut reference = Self::new(SinusoidParameters {
            amplitude_rad: table.amplitude_rad.uniform().unwrap_or(0.0),
            angular_frequency_rad_per_s: table.angular_frequency_rad_per_s,
            phase_step_rad,
            offset_rad: offset.uniform().unwrap_or(0.0),
        });
        if let PerJoint::Each(amplitude_rad) = table.amplitude_rad {
            reference = reference.with_amplitudes(amplitude_rad);
        }
        if let PerJoint::Each(offset_rad) = offset {
            reference = reference.with_offsets(offset_rad);
        }
        if let Some(phase_rad) = table.phase_rad {
            reference = reference.with_phases(phase_rad);
        }
        Ok(reference)
    }
}

impl<const N: usize> From<SinusoidParameters> for SinusoidReference<N> {
    fn from(parameters: SinusoidParameters) -> Self {
        Self::new(parameters)
    }
}

impl<const N: usize> SinusoidReference<N> {
    /// The reference of the paper's form with these parameters (the same A, o on every joint,
    /// φ_i = i φ).
    pub fn new(parameters: SinusoidParameters) -> Self {
        Self {
            uniform: Some(parameters),
            amplitude_rad: [parameters.amplitude_rad; N],
            angular_frequency_rad_per_s: parameters.angular_frequency_rad_per_s,
            offset_rad: [parameters.offset_rad; N],
            phases: Phases::Step {
                phase_step_rad: parameters.phase_step_rad,
                sin_cos: libm::sincos(parameters.phase_step_rad),
            },
        }
    }

    /// The paper's x_d,i = sin(t + iπ/5).
    pub fn paper() -> Self {
        Self::new(SinusoidParameters::paper())
    }

    /// The same reference with amplitude A_i on joint i (rad).
    pub fn with_amplitudes(mut self, amplitude_rad: [f64; N]) -> Self {
        self.amplitude_rad = amplitude_rad;
        self.uniform = None;
        self
    }

    /// The same reference with offset o_i on joint i (rad).
    pub fn with_offsets(mut self, offset_rad: [f64; N]) -> Self {
        self.offset_rad = offset_rad;
        self.uniform = None;
        self
    }

    /// The same reference with phase φ_i on joint i (rad) instead of i φ.
    pub fn with_phases(mut self, phase_rad: [f64; N]) -> Self {
        self.phases = Phases::Each {
            phase_rad,
            sin_cos: phase_rad.map(libm::sincos),
        };
        self.uniform = None;
        self
    }

    /// The one-number parameters it was made from, if no joint has an amplitude, offset or
    /// phase of its own (what a host that takes the paper's form, like the plant FMU, can be
    /// given).
    pub fn parameters(&self) -> Option<&SinusoidParameters> {
        self.uniform.as_ref()
    }

    /// A_i (rad).
    pub fn amplitude_rad(&self) -> &[f64; N] {
        &self.amplitude_rad
    }

    /// o_i (rad).
    pub fn offset_rad(&self) -> &[f64; N] {
        &self.offset_rad
    }

    /// ω (rad/s).
    pub fn angular_frequency_rad_per_s(&self) -> f64 {
        self.angular_frequency_rad_per_s
    }

    /// φ (rad), when joint i's phase is i φ (the paper's form); `None` when each joint has its own.
    pub fn phase_step_rad(&self) -> Option<f64> {
        match self.phases {
            Phases::Step { phase_step_rad, .. } => Some(phase_step_rad),
            Phases::Each { .. } => None,
        }
    }

    /// φ_i (rad): i φ in the paper's form, else each joint's own.
    pub fn phase_rad(&self) -> [f64; N] {
        match self.phases {
            Phases::Step { phase_step_rad, .. } => {
                std::array::from_fn(|i| (i + 1) as f64 * phase_step_rad)
            }
            Phases::Each { phase_rad, .. } => phase_rad,
        }
    }

    /// The reference and its first two derivatives at time `t` (s).
    #[inline]
    pub fn sample(&self, t: f64) -> ReferenceSample<N> {
        let mut out = ReferenceSample::default();
        self.for_each_joint(t, |i, s, c| {
            self.write_state(&mut out.q, &mut out.qd, i, s, c);
            out.qdd[i] = self.acceleration(i, s);
        });
        out
    }

    /// x_d (rad) and ẋ_d (rad/s) at time `t` (s) as a state, without ẍ_d: what the human's
    /// intent of τ_h needs (eq 2), for five fewer products a sample. The same bits as
    /// [`Self::sample`]'s `q` and `qd`. Always inlined: the plant compiles it into its AVX2 copy.
    #[inline(always)]
    pub fn sample_state(&self, t: f64) -> ArmStateN<N> {
        self.sample_state_from(libm::sincos(self.angle_rad(t)))
    }

    /// ω t (rad): the angle whose sine and cosine [`Self::sample_state_from`] takes.
    #[inline(always)]
    pub fn angle_rad(&self, t: f64) -> f64 {
        self.angular_frequency_rad_per_s * t
    }

    /// [`Self::sample_state`] from `libm::sincos` of [`Self::angle_rad`], computed by the caller
    /// (the plant computes several in one lane call, `exo_model::lane_trig`, with the same bits).
    #[inline(always)]
    pub fn sample_state_from(&self, sin_cos_rad: (f64, f64)) -> ArmStateN<N> {
        let mut out = ArmStateN {
            q: JointVectorN::zeros(),
            qd: JointVectorN::zeros(),
        };
        self.for_each_joint_from(sin_cos_rad, |i, s, c| {
            self.write_state(&mut out.q, &mut out.qd, i, s, c);
        });
        out
    }

    /// `f(i, sin, cos)` of each joint's angle ω t + φ_i.
    #[inline(always)]
    fn for_each_joint(&self, t: f64, f: impl FnMut(usize, f64, f64)) {
        // One sincos call (libm's, as in exo_model's Trig: cheaper than glibc's, the same on every
        // platform): each joint's angle ωt + φ_i follows by a rotation.
        self.for_each_joint_from(libm::sincos(self.angle_rad(t)), f);
    }

    /// [`Self::for_each_joint`] from (sin ωt, cos ωt).
    #[inline(always)]
    fn for_each_joint_from(&self, (s0, c0): (f64, f64), mut f: impl FnMut(usize, f64, f64)) {
        match &self.phases {
            Phases::Step {
                sin_cos: (sp, cp), ..
            } => {
                // Joint by joint through φ (the paper's form: these bits are pinned).
                let (mut s, mut c) = (s0, c0);
                for i in 0..N {
                    (s, c) = (s * cp + c * sp, c * cp - s * sp);
                    f(i, s, c);
                }
            }
            Phases::Each { sin_cos, .. } => {
                for (i, (sp, cp)) in sin_cos.iter().enumerate() {
                    f(i, s0 * cp + c0 * sp, c0 * cp - s0 * sp);
                }
            }
        }
    }

    /// Joint i's x_d and ẋ_d from sin and cos of its angle.
    #[inline(always)]
    fn write_state(
        &self,
        q: &mut JointVectorN<N>,
        qd: &mut JointVectorN<N>,
        i: usize,
        s: f64,
        c: f64,
    ) {
        let (a, w) = (self.amplitude_rad[i], self.angular_frequency_rad_per_s);
        q[i] = self.offset_rad[i] + a * s;
        qd[i] = a * w * c;
    }

    /// Joint i's ẍ_d from the sine of its angle.
    #[inline(always)]
    fn acceleration(&self, i: usize, s: f64) -> f64 {
        let (a, w) = (self.amplitude_rad[i], self.angular_frequency_rad_per_s);
        -a * w * w * s
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::*;
    use exo_model::JointVector;

    /// The sampling as it was before φ's rotation was cached (sin φ, cos φ at every call), and
    /// before joints could have parameters of their own (one A, one offset, i φ): the defaults
    /// of a `[reference]` table must give its bits.
    fn uncached_sample<const N: usize>(p: &SinusoidParameters, t: f64) -> ReferenceSample<N> {
        let (a, w) = (p.amplitude_rad, p.angular_frequency_rad_per_s);
        let (mut s, mut c) = libm::sincos(w * t);
        let (sp, cp) = libm::sincos(p.phase_step_rad);
        let mut out = ReferenceSample::default();
        for i in 0..N {
            (s, c) = (s * cp + c * sp, c * cp - s * sp);
            out.q[i] = p.offset_rad + a * s;
            out.qd[i] = a * w * c;
            out.qdd[i] = -a * w * w * s;
        }
        out
    }

    fn bits(v: &JointVector) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn cached_phase_rotation_gives_the_uncached_samples_bit_for_bit() {
        let mut rng = Pcg64::seed_from_u64(41);
        let mut params = vec![SinusoidParameters::paper()];
        params.extend((0..200).map(|_| SinusoidParameters {
            amplitude_rad: rng.random_range(-2.0..2.0),
            angular_frequency_rad_per_s: rng.random_range(0.0..20.0),
            phase_step_rad: rng.random_range(-7.0..7.0),
            offset_rad: rng.random_range(-1.0..1.0),
        }));
        for p in &params {
            let reference = SinusoidReference::new(*p);
            for _ in 0..50 {
                let t = rng.random_range(0.0..100.0);
                let (got, expected) = (reference.sample(t), uncached_sample(p, t));
                for (g, e) in [
                    (got.q, expected.q),
                    (got.qd, expected.qd),
                    (got.qdd, expected.qdd),
                ] {
                    assert_eq!(bits(&g), bits(&e), "{p:?} at t = {t}");
                }
            }
        }
    }

    /// Independent truth: each joint's sin(ωt + iφ) evaluated directly, to round-off.
    #[test]
    fn samples_are_the_sinusoid_and_its_derivatives() {
        let p = SinusoidParameters {
            amplitude_rad: 0.7,
            angular_frequency_rad_per_s: 2.0,
            phase_step_rad: 0.4,
            offset_rad: 0.1,
        };
        let reference = SinusoidReference::new(p);
        for t in [0.0, 0.3, 1.7, 12.5] {
            let r: ReferenceSample = reference.sample(t);
            for i in 0..N_JOINTS {
                let (s, c) = (2.0 * t + 0.4 * (i + 1) as f64).sin_cos();
                assert!((r.q[i] - (0.1 + 0.7 * s)).abs() < 1e-14);
                assert!((r.qd[i] - 1.4 * c).abs() < 1e-14);
                assert!((r.qdd[i] + 2.8 * s).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn deserialises_from_the_parameter_fields() {
        let text = "amplitude_rad = 0.5\nangular_frequency_rad_per_s = 1.0\nphase_step_rad = 0.2\n";
        let r: SinusoidReference = toml::from_str(text).unwrap();
        let expected = SinusoidReference::<N_JOINTS>::new(SinusoidParameters {
            amplitude_rad: 0.5,
            angular_frequency_rad_per_s: 1.0,
            phase_step_rad: 0.2,
            offset_rad: 0.0,
        });
        assert_eq!(r, expected);
        assert_eq!(r.sample(0.9), expected.sample(0.9));
        assert!(toml::from_str::<SinusoidReference>(&format!("{text}phase = 1.0\n")).is_err());
    }

    fn sample_bits<const N: usize>(r: &ReferenceSample<N>) -> Vec<u64> {
        r.q.iter()
            .chain(r.qd.iter())
            .chain(r.qdd.iter())
            .map(|x| x.to_bits())
            .collect()
    }

    fn table<const N: usize>(text: &str) -> Result<SinusoidReference<N>, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    /// A reference of the one-number form with random A, ω of either sign, φ, and an offset (0
    /// unless `with_offset`).
    fn random_parameters(rng: &mut Pcg64, with_offset: bool) -> SinusoidParameters {
        SinusoidParameters {
            amplitude_rad: rng.random_range(-2.0..2.0),
            angular_frequency_rad_per_s: rng.random_range(-20.0..20.0),
            phase_step_rad: rng.random_range(-7.0..7.0),
            offset_rad: if with_offset {
                rng.random_range(-1.0..1.0)
            } else {
                0.0
            },
        }
    }

    #[test]
    fn a_table_without_per_joint_keys_gives_the_one_number_form_bit_for_bit() {
        // t = 0 with a negative ω makes ωt = -0.0: the sign of a zero survives as before.
        let mut rng = Pcg64::seed_from_u64(26);
        for k in 0..200 {
            let p = random_parameters(&mut rng, k % 2 == 1);
            let mut text = format!(
                "amplitude_rad = {:?}\nangular_frequency_rad_per_s = {:?}\nphase_step_rad = {:?}\n",
                p.amplitude_rad, p.angular_frequency_rad_per_s, p.phase_step_rad
            );
            if k % 2 == 1 {
                text += &format!("offset_rad = {:?}\n", p.offset_rad);
            }
            let r7: SinusoidReference<7> = table(&text).unwrap();
            let r2: SinusoidReference<2> = table(&text).unwrap();
            assert_eq!(r7.parameters(), Some(&p));
            for t in [0.0, rng.random_range(0.0..100.0)] {
                assert_eq!(
                    sample_bits(&r7.sample(t)),
                    sample_bits(&uncached_sample::<7>(&p, t))
                );
                assert_eq!(
                    sample_bits(&r2.sample(t)),
                    sample_bits(&uncached_sample::<2>(&p, t))
                );
            }
        }
    }

    /// The state-only sample (the human intent's) is the full sample's x_d and ẋ_d bit for bit,
    /// in the paper's form (pinned by the uncached oracle) and with per-joint parameters.
    #[test]
    fn the_state_sample_has_the_full_samples_position_and_velocity_bits() {
        let mut rng = Pcg64::seed_from_u64(27);
        for k in 0..200 {
            let p = random_parameters(&mut rng, true);
            let mut r = SinusoidReference::<5>::new(p);
            if k % 2 == 1 {
                r = r
                    .with_amplitudes(std::array::from_fn(|_| rng.random_range(-2.0..2.0)))
                    .with_phases(std::array::from_fn(|_| rng.random_range(-7.0..7.0)));
            }
            for t in [0.0, -0.0, rng.random_range(0.0..100.0)] {
                let (state, full) = (r.sample_state(t), r.sample(t));
                assert_eq!(bits(&state.q), bits(&full.q), "{k} at {t}");
                assert_eq!(bits(&state.qd), bits(&full.qd), "{k} at {t}");
                if k % 2 == 0 {
                    let oracle = uncached_sample::<5>(&p, t);
                    assert_eq!(bits(&state.q), bits(&oracle.q));
                    assert_eq!(bits(&state.qd), bits(&oracle.qd));
                }
            }
        }
    }

    /// Independent truth: x_d,i = o_i + A_i sin(ωt + φ_i) and its derivatives, evaluated directly.
    fn assert_closed_form<const N: usize>(
        r: &SinusoidReference<N>,
        amplitude_rad: [f64; N],
        offset_rad: [f64; N],
        phase_rad: [f64; N],
    ) {
        let w = 1.3;
        for t in [0.0, 0.4, 2.9, 17.0] {
            let x = r.sample(t);
            for i in 0..N {
                let (s, c) = (w * t + phase_rad[i]).sin_cos();
                let a = amplitude_rad[i];
                assert!(
                    (x.q[i] - (offset_rad[i] + a * s)).abs() < 1e-14,
                    "joint {i} at {t}"
                );
                assert!((x.qd[i] - a * w * c).abs() < 1e-14, "joint {i} at {t}");
                assert!((x.qdd[i] + a * w * w * s).abs() < 1e-13, "joint {i} at {t}");
            }
        }
    }

    #[test]
    fn per_joint_amplitudes_offsets_and_phases_move_the_reference_as_the_closed_form_says() {
        let r: SinusoidReference<3> = table(
            "amplitude_rad = [0.5, 0.0, -1.5]\nangular_frequency_rad_per_s = 1.3\n\
             phase_step_rad = 0.25\noffset_rad = [-1.5, 0.2, 1.0]\n",
        )
        .unwrap();
        assert_eq!(r.parameters(), None);
        assert_closed_form(&r, [0.5, 0.0, -1.5], [-1.5, 0.2, 1.0], [0.25, 0.5, 0.75]);
        let r: SinusoidReference<3> = table(
            "amplitude_rad = 0.8\nangular_frequency_rad_per_s = 1.3\n\
             phase_rad = [0.0, 3.0, -1.0]\noffset_rad = 0.3\n",
        )
        .unwrap();
        assert_eq!(r.phase_rad(), [0.0, 3.0, -1.0]);
        assert_closed_form(&r, [0.8; 3], [0.3; 3], [0.0, 3.0, -1.0]);
        // One offset for every joint, written once, is the one-number form.
        let r: SinusoidReference<3> = table(
            "amplitude_rad = 0.8\nangular_frequency_rad_per_s = 1.3\nphase_step_rad = 0.1\n\
             offset_rad = -0.4\n",
        )
        .unwrap();
        assert!(r.parameters().is_some());
        assert_closed_form(&r, [0.8; 3], [-0.4; 3], [0.1, 0.2, 0.3]);
    }

    #[test]
    fn per_joint_lists_of_another_length_and_the_phase_keys_are_refused_by_name() {
        let base = "angular_frequency_rad_per_s = 1.0\n";
        for (key, list) in [
            (
                "amplitude_rad",
                "amplitude_rad = [1.0, 1.0, 1.0, 1.0, 1.0]\nphase_step_rad = 0.1",
            ),
            (
                "offset_rad",
                "amplitude_rad = 1.0\nphase_step_rad = 0.1\noffset_rad = [0.0, 1.0, 2.0, 3.0, 4.0]",
            ),
            (
                "phase_rad",
                "amplitude_rad = 1.0\nphase_rad = [0.0, 1.0, 2.0, 3.0, 4.0]",
            ),
        ] {
            let e = table::<7>(&format!("{base}{list}\n")).unwrap_err();
            assert!(
                e.contains(key) && e.contains("has 5 entries, the arm has 7 joints"),
                "{key}: {e}"
            );
        }
        let e = table::<2>(&format!(
            "{base}amplitude_rad = 1.0\nphase_step_rad = 0.1\nphase_rad = [0.0, 1.0]\n"
        ))
        .unwrap_err();
        assert!(
            e.contains("`phase_step_rad` and `phase_rad` both given"),
            "{e}"
        );
        let e = table::<2>(&format!("{base}amplitude_rad = 1.0\n")).unwrap_err();
        assert!(e.contains("missing `phase_step_rad`"), "{e}");
    }
}
