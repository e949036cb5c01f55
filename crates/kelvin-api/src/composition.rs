//! Bulk composition of the envelope as mass fractions.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Mass fractions of hydrogen `x`, helium `y` and metals `z` (x + y + z = 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Composition {
    /// Hydrogen mass fraction X.
    pub x: f64,
    /// Helium mass fraction Y.
    pub y: f64,
    /// Metal mass fraction Z.
    pub z: f64,
}

/// A composition that is not a set of mass fractions.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum CompositionError {
    /// A fraction is negative, above one or not finite.
    #[error("composition: {name} = {value} is not a mass fraction in [0, 1]")]
    OutOfRange {
        /// Which fraction ("y" or "z").
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// Y + Z exceeds one, leaving no room for hydrogen.
    #[error("composition: Y + Z = {sum} exceeds 1")]
    SumAboveOne {
        /// The sum Y + Z.
        sum: f64,
    },
}

impl Composition {
    /// Builds the composition from Y and Z, with X = 1 − Y − Z.
    pub fn from_y_z(y: f64, z: f64) -> Result<Self, CompositionError> {
        for (name, value) in [("y", y), ("z", z)] {
            if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
                return Err(CompositionError::OutOfRange { name, value });
            }
        }
        if y + z > 1.0 {
            return Err(CompositionError::SumAboveOne { sum: y + z });
        }
        Ok(Self {
            x: 1.0 - y - z,
            y,
            z,
        })
    }

    /// CR16 §2: Y = 0.25, Z = 0.03 ("solar values").
    pub fn cr16() -> Self {
        Self {
            x: 0.72,
            y: 0.25,
            z: 0.03,
        }
    }
}

impl Default for Composition {
    fn default() -> Self {
        Self::cr16()
    }
}
