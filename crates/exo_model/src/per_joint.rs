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
