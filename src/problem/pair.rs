//! Ranges `[min, max]` in the problem file: exactly two numbers. Serde's own `[f64; 2]` reads
//! the first two values of a longer array and drops the rest; every range key reads through
//! [`Pair`] instead, which counts what it was given.
//!
//! The message names no unit (serde does not know the key); the problem layer adds the key's
//! unit when it reports the error.

use std::collections::BTreeMap;
use std::fmt;

use serde::de::{Error, IgnoredAny, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};

/// What the message says is expected: the problem layer finds it to add the unit.
pub(super) const EXPECTED: &str = "2 values [min, max]";

/// A range `[min, max]` read from exactly two numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair(pub [f64; 2]);

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_seq(PairVisitor)
    }
}

struct PairVisitor;

impl<'de> Visitor<'de> for PairVisitor {
    type Value = Pair;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(EXPECTED)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Pair, A::Error> {
        let mut values = [0.0; 2];
        let mut count = 0usize;
        for value in &mut values {
            match seq.next_element::<f64>()? {
                Some(v) => {
                    *value = v;
                    count += 1;
                }
                None => break,
            }
        }
        if count == 2 {
            // Count the surplus (of any type) so that the message says how many there are.
            while seq.next_element::<IgnoredAny>()?.is_some() {
                count += 1;
            }
        }
        if count == 2 {
            Ok(Pair(values))
        } else {
            Err(A::Error::custom(format!(
                "expected {EXPECTED}, found {count}"
            )))
        }
    }
}

/// `deserialize_with` for a `[f64; 2]` key.
pub(super) fn exact<'de, D: Deserializer<'de>>(deserializer: D) -> Result<[f64; 2], D::Error> {
    Pair::deserialize(deserializer).map(|p| p.0)
}

/// `deserialize_with` for an optional `[f64; 2]` key (with `#[serde(default)]`).
pub(super) fn optional<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<Option<[f64; 2]>, D::Error> {
    exact(deserializer).map(Some)
}

/// `deserialize_with` for a table of named `[f64; 2]` ranges.
pub(super) fn by_name<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<BTreeMap<String, [f64; 2]>, D::Error> {
    let named = BTreeMap::<String, Pair>::deserialize(deserializer)?;
    Ok(named.into_iter().map(|(k, p)| (k, p.0)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    struct Ranges {
        #[serde(deserialize_with = "exact")]
        band_hz: [f64; 2],
    }

    fn read(text: &str) -> Result<[f64; 2], String> {
        toml::from_str::<Ranges>(text)
            .map(|r| r.band_hz)
            .map_err(|e| e.message().to_string())
    }

    #[test]
    fn exactly_two_values_are_a_range() {
        assert_eq!(read("band_hz = [50, 2e4]"), Ok([50.0, 2e4]));
        assert_eq!(
            read("band_hz = [1.0, 2.0, 3.0]"),
            Err("expected 2 values [min, max], found 3".into())
        );
        assert_eq!(
            read("band_hz = [1.0, 2.0, \"x\", {}]"),
            Err("expected 2 values [min, max], found 4".into())
        );
        assert_eq!(
            read("band_hz = [1.0]"),
            Err("expected 2 values [min, max], found 1".into())
        );
        assert_eq!(
            read("band_hz = []"),
            Err("expected 2 values [min, max], found 0".into())
        );
    }
}
