//! Physical and astronomical constants in cgs.
//!
//! Fundamental constants: CODATA 2018 (Tiesinga et al. 2021, Rev. Mod. Phys. 93, 025010);
//! the SI-defining constants (c, h, k_B, e, N_A) are exact.
//! Solar, terrestrial and jovian values: IAU 2015 Resolution B3 nominal values
//! (Prša et al. 2016, AJ 152, 41); masses follow from the nominal GM and CODATA G.
//! The astronomical unit is IAU 2012 Resolution B2 (exact); a year is the Julian year.

/// Newtonian constant of gravitation G [cm³ g⁻¹ s⁻²] (CODATA 2018).
pub const G_CGS: f64 = 6.674_30e-8;
/// Speed of light c [cm s⁻¹] (exact).
pub const C_LIGHT_CGS: f64 = 2.997_924_58e10;
/// Planck constant h [erg s] (exact).
pub const H_PLANCK_CGS: f64 = 6.626_070_15e-27;
/// Boltzmann constant k_B [erg K⁻¹] (exact).
pub const K_BOLTZMANN_CGS: f64 = 1.380_649e-16;
/// Avogadro constant N_A [mol⁻¹] (exact).
pub const N_AVOGADRO: f64 = 6.022_140_76e23;
/// Stefan–Boltzmann constant σ [erg cm⁻² s⁻¹ K⁻⁴] (CODATA 2018, exact to the digits given).
pub const SIGMA_SB_CGS: f64 = 5.670_374_419e-5;
/// Radiation constant a = 4σ/c [erg cm⁻³ K⁻⁴].
pub const A_RAD_CGS: f64 = 4.0 * SIGMA_SB_CGS / C_LIGHT_CGS;
/// Atomic mass constant m_u [g] (CODATA 2018).
pub const M_U_CGS: f64 = 1.660_539_066_60e-24;
/// Proton mass m_p [g] (CODATA 2018).
pub const M_PROTON_CGS: f64 = 1.672_621_923_69e-24;
/// Electron mass m_e [g] (CODATA 2018).
pub const M_ELECTRON_CGS: f64 = 9.109_383_701_5e-28;
/// Mass of the hydrogen atom m_H = 1.007 825 032 u [g] (AME2016 ¹H atomic mass × m_u).
pub const M_HYDROGEN_CGS: f64 = 1.007_825_032 * M_U_CGS;
/// Mass of the ⁴He atom m_He = 4.002 603 254 u [g] (AME2016).
pub const M_HELIUM_CGS: f64 = 4.002_603_254 * M_U_CGS;
/// Electron volt [erg] (exact).
pub const EV_CGS: f64 = 1.602_176_634e-12;

/// Nominal solar mass parameter GM☉ [cm³ s⁻²] (IAU 2015 B3).
pub const GM_SUN_CGS: f64 = 1.327_124_4e26;
/// Solar mass M☉ = GM☉/G [g].
pub const M_SUN_CGS: f64 = GM_SUN_CGS / G_CGS;
/// Nominal solar radius R☉ [cm] (IAU 2015 B3).
pub const R_SUN_CGS: f64 = 6.957e10;
/// Nominal solar luminosity L☉ [erg s⁻¹] (IAU 2015 B3).
pub const L_SUN_CGS: f64 = 3.828e33;
/// Nominal solar effective temperature [K] (IAU 2015 B3).
pub const TEFF_SUN_K: f64 = 5772.0;

/// Nominal terrestrial mass parameter GM⊕ [cm³ s⁻²] (IAU 2015 B3).
pub const GM_EARTH_CGS: f64 = 3.986_004e20;
/// Earth mass M⊕ = GM⊕/G [g].
pub const M_EARTH_CGS: f64 = GM_EARTH_CGS / G_CGS;
/// Nominal equatorial Earth radius R⊕ [cm] (IAU 2015 B3).
pub const R_EARTH_CGS: f64 = 6.378_1e8;

/// Nominal jovian mass parameter GM_J [cm³ s⁻²] (IAU 2015 B3).
pub const GM_JUPITER_CGS: f64 = 1.266_865_3e23;
/// Jupiter mass M_J = GM_J/G [g].
pub const M_JUPITER_CGS: f64 = GM_JUPITER_CGS / G_CGS;
/// Nominal equatorial Jupiter radius R_J [cm] (IAU 2015 B3).
pub const R_JUPITER_CGS: f64 = 7.149_2e9;

/// Astronomical unit [cm] (IAU 2012 B2, exact).
pub const AU_CGS: f64 = 1.495_978_707e13;
/// Julian year [s] (365.25 d of 86 400 s).
pub const YEAR_S: f64 = 365.25 * 86_400.0;
/// One gigayear (Julian) [s].
pub const GYR_S: f64 = 1.0e9 * YEAR_S;
/// One megayear (Julian) [s].
pub const MYR_S: f64 = 1.0e6 * YEAR_S;

/// F⊕: bolometric solar flux at 1 AU, L☉ / (4π AU²) [erg cm⁻² s⁻¹] (≈ 1361 W m⁻², the
/// IAU 2015 B3 nominal total solar irradiance).
pub const F_EARTH_CGS: f64 = L_SUN_CGS / (4.0 * std::f64::consts::PI * AU_CGS * AU_CGS);

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn derived_masses_match_iau_2015_b3_quoted_values() {
        // IAU 2015 B3 quotes M☉ ≈ 1.988 48e33 g with CODATA 2014 G; with CODATA 2018 G
        // the ratio changes by < 1e-4.
        assert_relative_eq!(M_SUN_CGS, 1.988_4e33, max_relative = 2e-4);
        assert_relative_eq!(M_EARTH_CGS, 5.972_2e27, max_relative = 2e-4);
        assert_relative_eq!(M_JUPITER_CGS, 1.898_1e30, max_relative = 2e-4);
    }

    #[test]
    fn solar_constant_is_the_nominal_tsi() {
        // IAU 2015 B3: nominal total solar irradiance S☉ = 1361 W m⁻².
        assert_relative_eq!(F_EARTH_CGS, 1.361e6, max_relative = 1e-3);
    }
}
