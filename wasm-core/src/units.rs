//! Model units: the core works in meters; a model in other units is scaled to
//! meters as it is loaded. STL and OBJ carry no unit and glTF files are often
//! exported in centimetres or millimetres, so "auto" guesses from the size.

use crate::error::{Error, Result};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Unit {
    #[default]
    M,
    Cm,
    Mm,
}

/// What the caller asks for: a unit, or a guess.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UnitChoice {
    /// Meters (glTF's unit): the default.
    #[default]
    Meters,
    Given(Unit),
    Auto,
}

/// Organs are 2–40 cm across (a bounding-box diagonal): the range "auto" aims for.
pub const ORGAN_SIZE_M: (f64, f64) = (0.02, 0.40);

impl Unit {
    pub const ALL: [Unit; 3] = [Unit::M, Unit::Cm, Unit::Mm];

    pub fn meters(self) -> f64 {
        match self {
            Unit::M => 1.0,
            Unit::Cm => 0.01,
            Unit::Mm => 0.001,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Unit::M => "m",
            Unit::Cm => "cm",
            Unit::Mm => "mm",
        }
    }

    /// The unit that makes a model of this size (diagonal, in its own units) an
    /// organ: the one whose size in meters falls in `ORGAN_SIZE_M`, nearest its
    /// middle (log scale) when several do, nearest the range when none does.
    pub fn guess(size: f64) -> Unit {
        let (low, high) = ORGAN_SIZE_M;
        let middle = (low * high).sqrt();
        let miss = |unit: &Unit| {
            let meters = size * unit.meters();
            let outside = if meters < low {
                (low / meters).ln()
            } else if meters > high {
                (meters / high).ln()
            } else {
                0.0
            };
            (outside, (meters / middle).ln().abs())
        };
        Unit::ALL
            .into_iter()
            .min_by(|a, b| {
                miss(a)
                    .partial_cmp(&miss(b))
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .unwrap_or(Unit::M)
    }
}

impl UnitChoice {
    pub fn parse(text: &str) -> Result<Self> {
        Ok(match text {
            "m" => Self::Given(Unit::M),
            "cm" => Self::Given(Unit::Cm),
            "mm" => Self::Given(Unit::Mm),
            "auto" => Self::Auto,
            other => {
                return Err(Error::argument(format!(
                    "units must be \"m\", \"cm\", \"mm\" or \"auto\", got \"{other}\""
                )))
            }
        })
    }

    /// The unit for a model of this size in its own units, and whether it was guessed.
    pub fn resolve(self, size: f64) -> (Unit, bool) {
        match self {
            Self::Meters => (Unit::M, false),
            Self::Given(unit) => (unit, false),
            Self::Auto => (Unit::guess(size), true),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn organ_sizes_pick_the_unit_a_person_would() {
        assert_eq!(Unit::guess(0.2), Unit::M);
        assert_eq!(Unit::guess(6.4), Unit::Cm);
        assert_eq!(Unit::guess(18.0), Unit::Cm);
        assert_eq!(Unit::guess(314.0), Unit::Mm);
        assert_eq!(Unit::guess(1e-6), Unit::M);
        assert_eq!(Unit::guess(1e6), Unit::Mm);
    }
}
