//! Per-joint lists of any length `N` in TOML (serde implements arrays only for sizes it lists, not
//! for a const generic): read as a list, then checked against the arm's joint count, so that a
//! scenario for a 7-joint arm refuses a 5-entry list by saying so.

use serde::{Deserialize, Deserializer};

/// `[T; N]` from a list of exactly `N` entries; the error names the length found and the rule.
pub fn deserialize<'de, D, T, const N: usize>(deserializer: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    let list = Vec::<T>::deserialize(deserializer)?;
    let found = list.len();
    list.try_into().map_err(|_| {
        serde::de::Error::custom(format!(
            "has {found} entries, the arm has {N} joints (one entry per movable joint)"
        ))
    })
}

/// `Option<[T; N]>` as [`deserialize`], for optional per-joint keys (with `#[serde(default)]`).
pub fn deserialize_option<'de, D, T, const N: usize>(
    deserializer: D,
) -> Result<Option<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    #[derive(Deserialize)]
    struct Wrapped<T, const N: usize>(
        #[serde(deserialize_with = "deserialize")]
        #[serde(bound = "T: Deserialize<'de>")]
        [T; N],
    );
    Ok(Option::<Wrapped<T, N>>::deserialize(deserializer)?.map(|w| w.0))
}

/// Writes `[T; N]` as a list (the `Serialize` counterpart of [`deserialize`], for metrics records).
pub fn serialize<S, T, const N: usize>(values: &[T; N], serializer: S) -> Result<S::Ok, S::Error>
where
    S: serde::Serializer,
    T: serde::Serialize,
{
    serializer.collect_seq(values.iter())
}

/// A per-joint quantity that a scenario writes either as one number, the same for every joint,
/// or as a list of one entry per joint (`stiffness_nm_per_rad = 50.0` or `= [50.0, 20.0]`).
/// Kept as written, so that the one-number form can keep its own (scalar) arithmetic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PerJoint<const N: usize> {
    /// One number for every joint.
    All(f64),
    /// One number per joint.
    Each([f64; N]),
}

impl<const N: usize> PerJoint<N> {
    /// Joint `i`'s value (0-based).
    #[inline]
    pub fn get(&self, i: usize) -> f64 {
        match self {
            Self::All(v) => *v,
            Self::Each(values) => values[i],
        }
    }

    /// Every joint's value.
    pub fn to_array(&self) -> [f64; N] {
        match self {
            Self::All(v) => [*v; N],
            Self::Each(values) => *values,
        }
    }

    /// The one number, when it was written as one.
    pub fn uniform(&self) -> Option<f64> {
        match self {
            Self::All(v) => Some(*v),
            Self::Each(_) => None,
        }
    }
}

impl<'de, const N: usize> Deserialize<'de> for PerJoint<N> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor<const N: usize>;

        impl<'de, const N: usize> serde::de::Visitor<'de> for Visitor<N> {
            type Value = PerJoint<N>;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(
                    f,
                    "a number (every joint) or a list of {N} numbers (one per joint)"
                )
            }

            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(PerJoint::All(v))
            }

            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(PerJoint::All(v as f64))
            }

            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(PerJoint::All(v as f64))
            }

            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                seq: A,
            ) -> Result<Self::Value, A::Error> {
                let values = deserialize(serde::de::value::SeqAccessDeserializer::new(seq))?;
                Ok(PerJoint::Each(values))
            }
        }

        deserializer.deserialize_any(Visitor::<N>)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    #[derive(Debug, Deserialize)]
    struct Table {
        gain: PerJoint<3>,
    }

    fn parse(text: &str) -> Result<PerJoint<3>, String> {
        toml::from_str::<Table>(text)
            .map(|t| t.gain)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn one_number_is_every_joint_and_a_list_is_each_joint() {
        assert_eq!(parse("gain = 2.5").unwrap(), PerJoint::All(2.5));
        assert_eq!(parse("gain = 3").unwrap(), PerJoint::All(3.0));
        let each = parse("gain = [1.0, 2, -3.5]").unwrap();
        assert_eq!(each, PerJoint::Each([1.0, 2.0, -3.5]));
        assert_eq!((each.get(1), each.uniform()), (2.0, None));
        assert_eq!(PerJoint::<3>::All(2.5).to_array(), [2.5; 3]);
        assert_eq!(PerJoint::<3>::All(2.5).uniform(), Some(2.5));
    }

    #[test]
    fn a_list_of_another_length_names_the_key_the_length_and_the_joint_count() {
        let e = parse("gain = [1.0, 2.0]").unwrap_err();
        assert!(
            e.contains("gain") && e.contains("has 2 entries, the arm has 3 joints"),
            "{e}"
        );
        let e = parse("gain = \"x\"").unwrap_err();
        assert!(
            e.contains("a number (every joint) or a list of 3 numbers"),
            "{e}"
        );
    }
}
