//! Rosseland-mean opacities for H/He planetary envelopes, as MESA r7623 provided them to
//! Chen & Rogers (2016, ApJ 831, 180; "CR16") §2.
//!
//! Four prescriptions, each implementing [`kelvin_api::Opacity`]:
//!
//! | id | type | what |
//! |---|---|---|
//! | `freedman08` | [`Freedman08`] | MESA's `lowT_Freedman11` table (Freedman et al. 2008 + 2011 update), C¹ bicubic in (log R, log T), with an optional metallicity scaling from the Freedman et al. (2014) fit |
//! | `freedman14` | [`Freedman14`] | the Freedman et al. (2014) analytic fit, eqs. (3)–(5), in (P, T); the trait uses an ideal-gas pressure |
//! | `opal_gs98` | [`OpalGs98`] | OPAL Type 1 GS98 tables (Iglesias & Rogers 1996), linear in log κ in X and Z among six embedded tables, C¹ in (log R, log T) |
//! | `mesa_r7623` | [`Cr16Opacity`] | the MESA r7623 combination: Freedman below, OPAL above, blended in log T over 3.80–3.88, plus documented extensions beyond the tables |
//!
//! Conventions: inputs are `ln ρ` [g cm⁻³] and `ln T` \[K\]; outputs `ln κ` [cm² g⁻¹] and
//! `∂ln κ/∂ln ρ|_T`, `∂ln κ/∂ln T|_ρ`. Tables are on log10 T × log10 R with
//! R = ρ / T6³ (T6 = T / 10⁶ K), so log10 R = log10 ρ − 3 log10 T + 18 and
//! `∂ln κ/∂ln ρ|_T = ∂log10 κ/∂log10 R`, `∂ln κ/∂ln T|_ρ = ∂log10 κ/∂log10 T|_R − 3 ∂log10 κ/∂log10 R`.
//!
//! Table text parsers are functions of `&str` ([`parse_mesa_kap`], [`parse_opal_txt`],
//! [`parse_freedman08_raw`]) so that malformed input can be tested; the embedded tables are
//! parsed when a prescription is constructed, never read from disk at run time.
#![deny(missing_docs)]

pub mod config;
pub mod cr16;
pub mod freedman08;
pub mod freedman14;
pub mod opal_gs98;
pub mod table;
pub mod tabulated;

/// SHA-256 checksums of the opacity tables embedded in this crate (`sha256sum` format:
/// digest, two spaces, file name under `data/`).
pub const SHA256SUMS: &str = include_str!("../data/SHA256SUMS");

pub use cr16::{BlendShape, Cr16Opacity, Cr16Options};
pub use freedman08::{Freedman08, FreedmanZScaling};
pub use freedman14::{Freedman14, Freedman14Domain, Freedman14Value};
pub use opal_gs98::OpalGs98;
pub use table::{parse_freedman08_raw, parse_mesa_kap, parse_opal_txt, Freedman08Point, KapTable};
pub use tabulated::Tabulated;

use kelvin_api::{Composition, KapError, KapState};
use std::f64::consts::LN_10;

/// log10 κ and its partials in the tables' own variables (log10 R, log10 T).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LogKap {
    /// log10 κ [cm² g⁻¹].
    pub f: f64,
    /// ∂ log10 κ / ∂ log10 R at constant T.
    pub f_u: f64,
    /// ∂ log10 κ / ∂ log10 T at constant R.
    pub f_v: f64,
}

impl LogKap {
    /// Converts to the trait's (ln ρ, ln T) partials (see the crate docs for the chain rule).
    #[inline]
    pub(crate) fn to_state(self, frac_lowt: f64) -> KapState {
        KapState {
            ln_kappa: self.f * LN_10,
            d_ln_kappa_d_ln_rho: self.f_u,
            d_ln_kappa_d_ln_t: self.f_v - 3.0 * self.f_u,
            frac_lowt,
        }
    }

    /// `(1 − w) a + w b` in log10 κ, with `dw_dv` = ∂w/∂log10 T and `dw_du` = ∂w/∂log10 R.
    #[inline]
    pub(crate) fn blend_log(a: Self, b: Self, w: f64, dw_du: f64, dw_dv: f64) -> Self {
        let d = b.f - a.f;
        Self {
            f: a.f + w * d,
            f_u: a.f_u + w * (b.f_u - a.f_u) + dw_du * d,
            f_v: a.f_v + w * (b.f_v - a.f_v) + dw_dv * d,
        }
    }
}

/// The C¹ "smoothstep" weight w(x) = s²(3 − 2s), s = (x − a)/(b − a) limited to [0, 1], and
/// dw/dx. It is 0 for x ≤ a, 1 for x ≥ b, with zero slope at both ends, so a blend
/// (1 − w) f + w g is C¹ wherever f and g are.
#[inline]
pub(crate) fn smoothstep(x: f64, a: f64, b: f64) -> (f64, f64) {
    let h = b - a;
    let s = (x - a) / h;
    if s <= 0.0 {
        (0.0, 0.0)
    } else if s >= 1.0 {
        (1.0, 0.0)
    } else {
        (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s) / h)
    }
}

/// (log10 R, log10 T) from (ln ρ, ln T): log10 R = log10 ρ − 3 log10 T + 18.
#[inline]
pub(crate) fn log10_r_t(ln_rho: f64, ln_t: f64) -> (f64, f64) {
    let log10_t = ln_t / LN_10;
    (ln_rho / LN_10 - 3.0 * log10_t + 18.0, log10_t)
}

/// Checks that ln ρ and ln T are finite and the composition holds mass fractions.
pub(crate) fn check_input(
    kap: &'static str,
    comp: &Composition,
    ln_rho: f64,
    ln_t: f64,
) -> Result<(), KapError> {
    for (what, value) in [("ln_rho", ln_rho), ("ln_t", ln_t)] {
        if !value.is_finite() {
            return Err(KapError::InvalidInput { kap, what, value });
        }
    }
    for (what, value) in [
        ("composition x", comp.x),
        ("composition y", comp.y),
        ("composition z", comp.z),
    ] {
        if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
            return Err(KapError::InvalidInput { kap, what, value });
        }
    }
    Ok(())
}

/// (ln ρ, ln T) from linear ρ [g cm⁻³] and T \[K\], rejecting non-positive or non-finite values.
pub(crate) fn ln_of_rho_t(kap: &'static str, rho: f64, t: f64) -> Result<(f64, f64), KapError> {
    for (what, value) in [("rho", rho), ("t", t)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(KapError::InvalidInput { kap, what, value });
        }
    }
    Ok((rho.ln(), t.ln()))
}

/// Checks that a result is finite before it leaves the crate.
pub(crate) fn check_output(
    kap: &'static str,
    s: KapState,
    ln_rho: f64,
    ln_t: f64,
) -> Result<KapState, KapError> {
    if s.ln_kappa.is_finite()
        && s.d_ln_kappa_d_ln_rho.is_finite()
        && s.d_ln_kappa_d_ln_t.is_finite()
    {
        Ok(s)
    } else {
        Err(KapError::OutOfDomain {
            kap,
            log10_rho: ln_rho / LN_10,
            log10_t: ln_t / LN_10,
            reason: format!("non-finite result ln kappa = {}", s.ln_kappa),
        })
    }
}
