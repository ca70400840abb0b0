//! Counts that size what the program allocates, bounded where they are read: a count of
//! 2^31 patches would ask for 16 GB before any check of sense could refuse it.

use serde::de::Error;
use serde::{Deserialize, Deserializer};

/// `deserialize_with` for a count of at most `MAX`.
pub(super) fn at_most<'de, D: Deserializer<'de>, const MAX: u32>(
    deserializer: D,
) -> Result<u32, D::Error> {
    let count = u32::deserialize(deserializer)?;
    if count > MAX {
        return Err(D::Error::custom(format!(
            "expected a whole number of at most {MAX}, found {count}"
        )));
    }
    Ok(count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    struct Patches {
        #[serde(deserialize_with = "at_most::<_, 8>")]
        count: u32,
    }

    #[test]
    fn a_count_above_its_bound_is_refused() {
        let read = |t: &str| toml::from_str::<Patches>(t).map(|p| p.count);
        assert_eq!(read("count = 8").ok(), Some(8));
        let err = read("count = 9").expect_err("above the bound");
        assert_eq!(
            err.message(),
            "expected a whole number of at most 8, found 9"
        );
    }
}
