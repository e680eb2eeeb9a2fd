//! The constant sets of the closed-form model, as data.

use serde::Deserialize;

use crate::ModelError;

/// Inertial constants I1..I24 and the elbow motor inertia Im3 (kg·m²), named as in Table A1.
///
/// Im3 is missing from the paper's table; Armstrong's 0.827 is used (`model.md` correction 5).
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaConstants {
    #[serde(rename = "I1")]
    pub i1: f64,
    #[serde(rename = "I2")]
    pub i2: f64,
    #[serde(rename = "I3")]
    pub i3: f64,
    #[serde(rename = "I4")]
    pub i4: f64,
    #[serde(rename = "I5")]
    pub i5: f64,
    #[serde(rename = "I6")]
    pub i6: f64,
    #[serde(rename = "I7")]
    pub i7: f64,
    #[serde(rename = "I8")]
    pub i8: f64,
    #[serde(rename = "I9")]
    pub i9: f64,
    #[serde(rename = "I10")]
    pub i10: f64,
    #[serde(rename = "I11")]
    pub i11: f64,
    #[serde(rename = "I12")]
    pub i12: f64,
    #[serde(rename = "I13")]
    pub i13: f64,
    #[serde(rename = "I14")]
    pub i14: f64,
    #[serde(rename = "I15")]
    pub i15: f64,
    #[serde(rename = "I16")]
    pub i16: f64,
    #[serde(rename = "I17")]
    pub i17: f64,
    #[serde(rename = "I18")]
    pub i18: f64,
    #[serde(rename = "I19")]
    pub i19: f64,
    #[serde(rename = "I20")]
    pub i20: f64,
    #[serde(rename = "I21")]
    pub i21: f64,
    #[serde(rename = "I22")]
    pub i22: f64,
    #[serde(rename = "I23")]
    pub i23: f64,
    #[serde(rename = "I24")]
    pub i24: f64,
    #[serde(rename = "Im3")]
    pub im3: f64,
}

/// Gravitational constants g1..g5 (N·m), named as in Table A2.
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravityConstants {
    pub g1: f64,
    pub g2: f64,
    pub g3: f64,
    pub g4: f64,
    pub g5: f64,
}

/// A complete constant set: the paper's Table A1/A2 (plus Im3), or Armstrong's original values.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperConstants {
    /// Short name of the set (`paper`, `armstrong`).
    pub name: String,
    /// Where the numbers come from.
    #[serde(default)]
    pub source: String,
    /// Table A1 (kg·m²).
    pub inertia_kg_m2: InertiaConstants,
    /// Table A2 (N·m).
    pub gravity_nm: GravityConstants,
}

impl PaperConstants {
    /// The same arm with every inertia constant (Table A1, kg·m²) times `factor`, the gravity
    /// constants unchanged: the ±20 % inertia mismatch of the robustness study.
    pub fn with_inertia_scaled(&self, factor: f64) -> Self {
        let i = &self.inertia_kg_m2;
        let s = |v: f64| v * factor;
        Self {
            name: format!("{} (inertia ×{factor})", self.name),
            source: self.source.clone(),
            inertia_kg_m2: InertiaConstants {
                i1: s(i.i1),
                i2: s(i.i2),
                i3: s(i.i3),
                i4: s(i.i4),
                i5: s(i.i5),
                i6: s(i.i6),
                i7: s(i.i7),
                i8: s(i.i8),
                i9: s(i.i9),
                i10: s(i.i10),
                i11: s(i.i11),
                i12: s(i.i12),
                i13: s(i.i13),
                i14: s(i.i14),
                i15: s(i.i15),
                i16: s(i.i16),
                i17: s(i.i17),
                i18: s(i.i18),
                i19: s(i.i19),
                i20: s(i.i20),
                i21: s(i.i21),
                i22: s(i.i22),
                i23: s(i.i23),
                i24: s(i.i24),
                im3: s(i.im3),
            },
            gravity_nm: self.gravity_nm,
        }
    }

    /// Parses and validates a constant set from TOML text (see `models/constants/paper.toml`).
    ///
    /// A missing, unknown or non-finite constant is an error that names it.
    pub fn from_toml_str(text: &str) -> Result<Self, ModelError> {
        let constants: Self = toml::from_str(text).map_err(|e| ModelError::Parse {
            message: e.to_string(),
        })?;
        constants.validate()?;
        Ok(constants)
    }

    /// Checks that every constant is finite.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (name, value) in self.named_values() {
            if !value.is_finite() {
                return Err(ModelError::NonFiniteConstant { name, value });
            }
        }
        Ok(())
    }

    /// Every constant with its TOML name, in table order.
    pub fn named_values(&self) -> [(&'static str, f64); 30] {
        let i = &self.inertia_kg_m2;
        let g = &self.gravity_nm;
        [
            ("I1", i.i1),
            ("I2", i.i2),
            ("I3", i.i3),
            ("I4", i.i4),
            ("I5", i.i5),
            ("I6", i.i6),
            ("I7", i.i7),
            ("I8", i.i8),
            ("I9", i.i9),
            ("I10", i.i10),
            ("I11", i.i11),
            ("I12", i.i12),
            ("I13", i.i13),
            ("I14", i.i14),
            ("I15", i.i15),
            ("I16", i.i16),
            ("I17", i.i17),
            ("I18", i.i18),
            ("I19", i.i19),
            ("I20", i.i20),
            ("I21", i.i21),
            ("I22", i.i22),
            ("I23", i.i23),
            ("I24", i.i24),
            ("Im3", i.im3),
            ("g1", g.g1),
            ("g2", g.g2),
            ("g3", g.g3),
            ("g4", g.g4),
            ("g5", g.g5),
        ]
    }
}
