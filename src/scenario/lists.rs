//! Fixed-length lists as scenario files write them: `size = [300, 200]`, `theta = [-3, 3]`.

use serde::de::Error;
use serde::{Deserialize, Deserializer};

/// Reads an optional list of exactly `N` elements, for `#[serde(default, deserialize_with
/// = …)]`: `size = [300, 200, 7]` is refused ("must be a list of 2 (got 3)") where serde's
/// arrays would keep the first two and drop the rest without a word.
pub(super) fn exactly<'de, D, T, const N: usize>(
    deserializer: D,
) -> Result<Option<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    let list = Vec::<T>::deserialize(deserializer)?;
    let length = list.len();
    list.try_into()
        .map(Some)
        .map_err(|_| D::Error::custom(format!("must be a list of {N} (got {length})")))
}
