//! XUV history of a solar-type star, Ribas et al. (2005, ApJ 622, 680).
//!
//! F_XUV(t, 1 AU) = F₀ (t / 1 Gyr)^(−β) erg cm⁻² s⁻¹ for t ≥ t_sat, held at the t_sat value
//! before: F₀ = 29.7, β = 1.23, t_sat = 0.1 Gyr (503.9 erg cm⁻² s⁻¹ at 1 AU when saturated).
//! Band: 1–1200 Å (Ribas abstract). Provenance (docs/physics-params.md §4): β VERIFIED-2 (VPLanet
//! `stellar.c` "RIBAS" model; a public MESA photoevaporation `run_star_extras`); F₀
//! VERIFIED-CODE (the same MESA code; it gives ≈ 4.6 at 4.56 Gyr); the 0.1 Gyr saturation is
//! the convention of codes following Ribas (the fitted sample starts near 0.1 Gyr).

use kelvin_api::constants::GYR_S;

/// F₀ [erg cm⁻² s⁻¹]: XUV flux at 1 AU and 1 Gyr.
pub const F_1AU_1GYR_ERG_CM2_S: f64 = 29.7;
/// β of F ∝ t^−β.
pub const EXPONENT: f64 = 1.23;
/// Saturation age \[Gyr\].
pub const T_SAT_GYR: f64 = 0.1;

/// F_XUV at 1 AU [erg cm⁻² s⁻¹] at age `age_s` ≥ 0 \[s\] (inputs assumed checked).
pub fn f_xuv_1au_erg_cm2_s(age_s: f64, f0: f64, beta: f64, t_sat_gyr: f64) -> f64 {
    let t_gyr = (age_s / GYR_S).max(t_sat_gyr);
    f0 * t_gyr.powf(-beta)
}
