//! The irradiation a planet receives: its equilibrium temperature from the bolometric flux.

use crate::constants::SIGMA_SB_CGS;

/// Equilibrium temperature [K] of a planet receiving the bolometric flux `f_bol_erg_cm2_s`
/// [erg cm⁻² s⁻¹] with Bond albedo `bond_albedo`: T_eq⁴ = (1 − A) F / (4σ), the full-
/// redistribution convention of CR16 §2.2 and MESA's `irradiation_flux`
/// (docs/physics-params.md §2c). The one place T_eq is formed; callers check F ≥ 0 and
/// A in [0, 1).
pub fn t_eq_k(f_bol_erg_cm2_s: f64, bond_albedo: f64) -> f64 {
    t_eq4_k4(f_bol_erg_cm2_s, bond_albedo).sqrt().sqrt()
}

/// T_eq⁴ = (1 − A) F / (4σ) [K⁴], as [`t_eq_k`] (for the irradiation term of T⁴ sums).
pub fn t_eq4_k4(f_bol_erg_cm2_s: f64, bond_albedo: f64) -> f64 {
    (1.0 - bond_albedo) * f_bol_erg_cm2_s / (4.0 * SIGMA_SB_CGS)
}

/// Default Bond albedo: the CR16 lineage's one constant for every planet
/// (docs/physics-params.md §8a), what `kelvin evolve` runs.
pub const DEFAULT_BOND_ALBEDO: f64 = 0.1;

/// The irradiation of a planet: the bolometric stellar flux at its orbit (normal incidence,
/// before albedo) and its Bond albedo, the one pair from which T_eq is formed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Irradiation {
    /// Bolometric flux at the orbit [erg cm⁻² s⁻¹], ≥ 0.
    pub f_bol_erg_cm2_s: f64,
    /// Bond albedo A, in [0, 1).
    pub bond_albedo: f64,
}

impl Irradiation {
    /// T_eq [K] ([`t_eq_k`]).
    pub fn t_eq_k(&self) -> f64 {
        t_eq_k(self.f_bol_erg_cm2_s, self.bond_albedo)
    }

    /// T_eq⁴ [K⁴] ([`t_eq4_k4`]).
    pub fn t_eq4_k4(&self) -> f64 {
        t_eq4_k4(self.f_bol_erg_cm2_s, self.bond_albedo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn earth_and_zero_flux() {
        // The IAU 2015 nominal solar constant 1361 W m⁻² (Prša et al. 2016) with A = 0.3 gives
        // the Earth's textbook 255 K (e.g. Pierrehumbert 2010, Principles of Planetary Climate,
        // §3.1: 255 K).
        let t = t_eq_k(1.361e6, 0.3);
        assert!((t - 254.6).abs() < 0.5, "{t}");
        assert_eq!(t_eq_k(0.0, 0.1), 0.0);
    }
}
