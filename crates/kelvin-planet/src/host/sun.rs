//! What "the Sun" means for the host's luminosity unit L☉ and the flux unit F⊕.
//!
//! - [`SunUnit::Iau2015`] (default): the IAU 2015 nominal solar luminosity, L☉ = 3.828e33
//!   erg s⁻¹ (IAU 2015 Resolution B3), and F⊕ = L☉/(4π AU²) = 1.361e6 erg cm⁻² s⁻¹.
//! - [`SunUnit::Sun5800K`]: the host of a public MESA driver of the CR16 code lineage
//!   (docs/physics-params.md §8a): a 5800 K blackbody of radius R☉ = 6.9598e10 cm,
//!   L☉ = 4π R☉² σ (5800 K)⁴ = 3.906e33 erg s⁻¹ (1.0204 IAU L☉). That driver pairs its
//!   fluxes with orbits, "10 F⊕" with a = 0.32 AU (and 0.1, 1000 F⊕ with 3.2, 0.032 AU,
//!   AU = 1.496e13 cm), so its F⊕ is the flux of that Sun at 0.32 AU divided by 10:
//!   F⊕ = σ (5800 K)⁴ (R☉/AU)² / (10 · 0.32²) = 1.3563e6 erg cm⁻² s⁻¹ (0.4 % below the IAU
//!   value). σ (5800 K)⁴ (R☉/AU)² itself, the flux at exactly 1 AU, is 1.3888e6: the orbit
//!   pairing, not 1 AU, defines the lineage's F⊕ (0.32² · 10 = 1.024, not 1).

use kelvin_api::constants::{L_SUN_CGS, SIGMA_SB_CGS};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Effective temperature of the lineage's Sun \[K\] (docs/physics-params.md §8a).
pub const LINEAGE_T_SUN_K: f64 = 5800.0;
/// Solar radius of the lineage's driver \[cm\] (docs/physics-params.md §8a).
pub const LINEAGE_R_SUN_CM: f64 = 6.9598e10;
/// Astronomical unit of the lineage's driver \[cm\] (docs/physics-params.md §8a).
pub const LINEAGE_AU_CM: f64 = 1.496e13;
/// The orbit \[lineage AU\] the lineage's driver pairs with 10 F⊕ (docs/physics-params.md §8a).
pub const LINEAGE_A_10_FEARTH_AU: f64 = 0.32;

/// The definition of L☉ and F⊕ a host uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SunUnit {
    /// IAU 2015 nominal L☉; F⊕ = L☉/(4π AU²).
    Iau2015,
    /// The lineage's 5800 K Sun: L☉ = 4π R☉² σ 5800⁴, 10 F⊕ at 0.32 AU (see the module doc).
    /// Default (docs/physics-params.md §8a).
    #[default]
    #[serde(rename = "sun5800k")]
    Sun5800K,
}

impl SunUnit {
    /// Config name (`iau2015`, `sun5800k`).
    pub fn name(self) -> &'static str {
        match self {
            SunUnit::Iau2015 => "iau2015",
            SunUnit::Sun5800K => "sun5800k",
        }
    }

    /// L☉ [erg s⁻¹].
    pub fn l_sun_erg_s(self) -> f64 {
        match self {
            SunUnit::Iau2015 => L_SUN_CGS,
            SunUnit::Sun5800K => {
                4.0 * PI
                    * LINEAGE_R_SUN_CM
                    * LINEAGE_R_SUN_CM
                    * SIGMA_SB_CGS
                    * LINEAGE_T_SUN_K.powi(4)
            }
        }
    }

    /// F⊕ [erg cm⁻² s⁻¹].
    pub fn f_earth_erg_cm2_s(self) -> f64 {
        match self {
            SunUnit::Iau2015 => kelvin_api::constants::F_EARTH_CGS,
            SunUnit::Sun5800K => {
                let a = LINEAGE_A_10_FEARTH_AU * LINEAGE_AU_CM;
                self.l_sun_erg_s() / (4.0 * PI * a * a) / 10.0
            }
        }
    }
}
