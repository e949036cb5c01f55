//! Tidal (Roche-lobe) correction of energy-limited escape, Erkaev et al. (2007, A&A 472, 329).
//!
//! K(ξ) = 1 − 3/(2ξ) + 1/(2ξ³), ξ = R_Hill / R_EUV, R_Hill = a (M_p / (3 M_*))^(1/3)
//! (CR16 §2.3). The exponent is the real 1/3 (a CR16-lineage routine writes Fortran integer
//! 1/3 = 0, which makes R_Hill = a and K ≈ 1; docs/physics-params.md §6). K → 1 for ξ → ∞ and K → 0
//! at ξ = 1 (Roche-lobe overflow).

use super::{check, EscapeError};
use crate::Req;

/// Hill radius a (M_p/(3M_*))^(1/3) \[cm\].
pub fn r_hill_cm(a_cm: f64, m_p_g: f64, m_star_g: f64) -> Result<f64, EscapeError> {
    let a = check("a_cm", a_cm, Req::Positive)?;
    let m = check("m_p_g", m_p_g, Req::Positive)?;
    let ms = check("m_star_g", m_star_g, Req::Positive)?;
    Ok(a * (m / (3.0 * ms)).cbrt())
}

/// K(ξ) = 1 − 3/(2ξ) + 1/(2ξ³) for ξ > 1; ξ ≤ 1 is Roche-lobe overflow (an error).
pub fn k_tide(xi: f64, r_hill_cm: f64, r_euv_cm: f64) -> Result<f64, EscapeError> {
    let xi = check("xi", xi, Req::Positive)?;
    if xi <= 1.0 {
        return Err(EscapeError::RocheLobeOverflow {
            xi,
            r_hill_cm,
            r_euv_cm,
        });
    }
    Ok(1.0 - 1.5 / xi + 0.5 / (xi * xi * xi))
}
