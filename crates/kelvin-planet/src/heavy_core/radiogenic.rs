//! Radiogenic heating of chondritic rock (CR16 §2.4).
//!
//! L_radio(t) = χ M_core Σ_i H_i e^(−λ_i t), λ_i = ln 2 / t½,i, t the planet age
//! (CR16 reset the age to zero after re-inflation, §2.1).
//!
//! - H_i (initial heating per gram of chondritic rock, erg g⁻¹ s⁻¹): ⁴⁰K 3.67 × 10⁻⁷,
//!   ²³⁵U 4.6 × 10⁻⁸, ²³⁸U 2.3 × 10⁻⁸, ²³²Th 1.3 × 10⁻⁸ — CR16 cite Hartmann (2004); the
//!   numbers are those of the CR16-lineage MESA code (`imalsky/PlanetSuite`
//!   `run_star_extras.f` and `thallatt/Photoevaporation`, docs/physics-params.md §1a;
//!   VERIFIED-CODE).
//! - Half-lives: the CR16 §2.4 text, ⁴⁰K 1.26 × 10⁹, ²³⁵U 7.04 × 10⁸, ²³⁸U 4.468 × 10⁹,
//!   ²³²Th 1.405 × 10¹⁰ yr (the lineage code uses the Steiger & Jäger 1977 decay constants
//!   instead; ΣH differs by ≤ 1.1 % over 0–10 Gyr, docs/physics-params.md §1a).

use super::{check, CoreError};
use crate::Req;
use kelvin_api::constants::YEAR_S;
use serde::{Deserialize, Serialize};

/// Radionuclide heating table (order: ⁴⁰K, ²³⁵U, ²³⁸U, ²³²Th).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RadiogenicParams {
    /// Initial specific heating H_i [erg g⁻¹ s⁻¹ of chondritic rock] for ⁴⁰K, ²³⁵U, ²³⁸U,
    /// ²³²Th. Default CR16/Hartmann (2004) via the lineage code: 3.67e-7, 4.6e-8, 2.3e-8,
    /// 1.3e-8.
    pub h_initial_erg_g_s: [f64; 4],
    /// Half-lives t½,i \[yr\], same order. Default CR16 §2.4: 1.26e9, 7.04e8, 4.468e9,
    /// 1.405e10.
    pub half_life_yr: [f64; 4],
}

impl Default for RadiogenicParams {
    fn default() -> Self {
        Self {
            h_initial_erg_g_s: [3.67e-7, 4.6e-8, 2.3e-8, 1.3e-8],
            half_life_yr: [1.26e9, 7.04e8, 4.468e9, 1.405e10],
        }
    }
}

impl RadiogenicParams {
    /// Isotope names, in table order.
    pub const ISOTOPES: [&'static str; 4] = ["K40", "U235", "U238", "Th232"];

    /// Checks the table (H ≥ 0, t½ > 0, finite).
    pub fn validate(&self) -> Result<(), CoreError> {
        for &h in &self.h_initial_erg_g_s {
            check("h_initial_erg_g_s", h, Req::NonNegative)?;
        }
        for &t in &self.half_life_yr {
            check("half_life_yr", t, Req::Positive)?;
        }
        Ok(())
    }

    /// Per-isotope heating H_i e^(−λ_i t) [erg g⁻¹ s⁻¹] at age `age_s` ≥ 0 \[s\].
    pub fn specific_power_by_isotope_erg_g_s(&self, age_s: f64) -> Result<[f64; 4], CoreError> {
        let t = check("age_s", age_s, Req::NonNegative)?;
        self.validate()?;
        let mut out = [0.0; 4];
        for (o, (&h, &th)) in out
            .iter_mut()
            .zip(self.h_initial_erg_g_s.iter().zip(self.half_life_yr.iter()))
        {
            let lambda_per_s = std::f64::consts::LN_2 / (th * YEAR_S);
            *o = h * (-lambda_per_s * t).exp();
        }
        Ok(out)
    }

    /// Σ_i H_i e^(−λ_i t) [erg g⁻¹ s⁻¹ of chondritic rock] at age `age_s` ≥ 0 \[s\].
    pub fn specific_power_erg_g_s(&self, age_s: f64) -> Result<f64, CoreError> {
        Ok(self.specific_power_by_isotope_erg_g_s(age_s)?.iter().sum())
    }
}
