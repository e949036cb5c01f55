//! Saumon, Chabrier & van Horn (1995, ApJS 99, 713; "SCvH95") hydrogen and helium tables,
//! mixed by the additive-volume rule with SCvH's ideal entropy of mixing, and extended by an
//! ideal H₂/H/He gas ([`crate::ideal`]) below the tables' lowest pressure and temperature.
//!
//! # What is computed
//! Each species (H, He, and optionally the metals) is evaluated at the total (P, T):
//! - inside the tables by a C¹ bicubic Hermite interpolant of the tabulated columns
//!   (log ρ, log S, log U, the four logarithmic derivatives, and the particle and electron
//!   numbers per nucleus formed from the concentration columns), on the rectilinear
//!   (log T, log P) grid with NaN beyond each isotherm's last pressure;
//! - below log P = 4 or log T = 2.10 by [`crate::ideal`], blended with the table over
//!   4.0 ≤ log P ≤ 4.6 and, below 1 bar, 2.10 ≤ log T ≤ 2.26 with a C² weight (quintic
//!   smoothsteps, see `table_weight`);
//! - below log T = 2.10 and up to [`low_t_extension_max_log10_p`] (log P 7.6 at log T 2.02,
//!   6.0 at 1.70) on ideal-gas isotherms anchored to the table's lowest isotherm
//!   ([`LOW_T_EXTENSION_ISOTHERMS`], `extend_low_t`), interpolated with the table;
//! - above log P 11.41 and below log T 3.62 on [`COLD_DENSE_EXTENSION_ISOTHERMS`] isotherms
//!   extrapolated from the table (`extend_cold_dense`).
//!
//! [`EosState::frac_table`] is the ideal-gas blend weight times the share of tabulated
//! (not extended) nodes in the interpolant: 1 = SCvH data only, 0 = extension only.
//!
//! The mixture (SCvH95 §5): 1/ρ = Σ X_k/ρ_k (additive volume), u = Σ X_k u_k and
//! s = Σ X_k s_k + s_mix, with SCvH95's ideal entropy of mixing (their §5; the authors' README
//! corrects the factor of their eq. (56) to 2/3, which this form has built in; the exact
//! equation numbers of the mixing formula were not checked against the paper), written in the
//! equivalent form
//! s_mix = k [g(N_H, N_He[, N_Z]) − g(N_e,H, N_e,He)], g(n) = N ln N − Σ n_i ln n_i, where N_k
//! is the number of free particles (electrons included) and N_e,k the number of free electrons
//! of component k per gram, from the tables' number concentrations.
//!
//! Two sets of first derivatives are kept, as MESA does with the SCvH columns:
//! - the partials of ln ρ, s, u in [`EosState`] are the exact derivatives of the returned
//!   values (what a Newton Jacobian differentiates);
//! - the response functions χ_ρ, χ_T, c_p, c_v, ∇_ad, Γ₁ use the tabulated derivative columns
//!   (interpolated themselves, so C¹ with exact partials), mixed consistently:
//!   ∇_ad = −(∂s/∂ln P)_T / (∂s/∂ln T)_P of the *mixture*, c_p = (∂s/∂ln T)_P,
//!   χ_ρ = 1 / (∂ln ρ/∂ln P)_T, χ_T = −(∂ln ρ/∂ln T)_P / (∂ln ρ/∂ln P)_T,
//!   c_v = c_p − P χ_T² / (ρ T χ_ρ), Γ₁ = χ_ρ / (1 − χ_T ∇_ad).
//!   The two sets agree to the tables' precision.
//!
//! Radiation is **not** included (the tables exclude the photon gas; planet envelopes are
//! gas-dominated: P_rad/P < 10⁻³ wherever CR16 envelopes go).
//!
//! # Entropy convention
//! `s` is the specific entropy in erg g⁻¹ K⁻¹ on SCvH95's absolute scale (their tables); the
//! ideal extension's zero point is shifted per species to match the table at
//! (log P, log T) = (4.0, [`LOG10_T_S_MATCH`]). [`crate::s_kb_per_baryon`] converts to
//! k_B per baryon (s m_u / k_B), the unit of CR16's s_max law.
//!
//! # Domain
//! log T ∈ [1.5, 7.06]; inside the tables up to each isotherm's maximum pressure; where the
//! ideal gas contributes (frac_table < 1) additionally log P ≤ [`LOG10_P_IDEAL_MAX`] and a Saha
//! hydrogen-ionisation estimate ≤ [`IONISATION_MAX`]. Anything else is
//! [`EosError::OutOfDomain`], never a clamp.
//!
//! # Plasma phase transition
//! The default is [`PptTreatment::Smoothed`]: `H_TAB_I` (interpolated across the PPT)
//! everywhere, which is what MESA's SCvH-based eosDT tables are built from, and the only
//! choice that is C¹ everywhere (the phase-1 table lists ∇_ad < 0 near the critical point).
//! With [`PptTreatment::PhaseTables`] the README §3 procedure is followed: for
//! 3.54 ≤ log T < 4.82 and 10.5 < log P < 14.1 hydrogen comes from `H_TAB_P1` below the
//! transition pressure (from `RHO_CRIT`, linear in log T, or 11.75 above the critical
//! log T = 4.18) and from `H_TAB_P2` above it. ρ and s jump across the transition (it is
//! first order) and by small amounts at the edges of that box: the EOS is C¹ everywhere else.

mod blend;
mod data;
mod extend;
mod fields;
pub(crate) mod grid;
mod mixture;
mod options;
pub mod parse;
mod ppt;
mod state;

pub use data::{joint_grid_bytes, verify_checksums, SHA256SUMS};
pub use extend::{
    low_t_extension_max_log10_p, COLD_DENSE_EXTENSION_ISOTHERMS, COLD_DENSE_MIN_LOG10_P,
    LOW_T_EXTENSION_ISOTHERMS,
};
pub use options::{MetalTreatment, Scvh95Options};
pub use parse::{parse_rho_crit, parse_table, CoexistencePoint, Isotherm, RawTable};
pub use ppt::{HydrogenTable, PptTreatment};
pub(crate) use state::validate;

use crate::ideal;
use data::Tables;
use kelvin_api::constants::{K_BOLTZMANN_CGS, M_U_CGS};
use kelvin_api::{Composition, Eos, EosError, EosState};
use std::f64::consts::LN_10;
use std::sync::Arc;

/// The EOS id (config string).
pub const ID: &str = "scvh95";

/// Lowest log10 T \[K\] of the domain (ideal gas below the tables' 2.10; H₂ is a dilute gas
/// there at P ≤ 10 bar but condenses near 20–30 K).
pub const LOG10_T_MIN: f64 = 1.5;
/// Highest log10 T \[K\] of the domain (the tables' last isotherm).
pub const LOG10_T_MAX: f64 = 7.06;
/// Lowest log10 P of the tables.
pub const LOG10_P_TABLE_MIN: f64 = 4.0;
/// Width in log10 P of the ideal-gas → table blend above [`LOG10_P_TABLE_MIN`] (3 table steps).
pub const LOG10_P_BLEND_WIDTH: f64 = 0.6;
/// Lowest log10 T of the tables.
pub const LOG10_T_TABLE_MIN: f64 = 2.10;
/// Width in log10 T of the ideal-gas → table blend above [`LOG10_T_TABLE_MIN`] (2 isotherms).
pub const LOG10_T_BLEND_WIDTH: f64 = 0.16;
/// log10 P above which the low-T blend is switched off (the table alone is used from
/// log T = 2.10): 1 bar.
pub const LOG10_P_T_BLEND_END: f64 = 6.0;
/// Width in log10 P of the taper that switches the low-T blend off below
/// [`LOG10_P_T_BLEND_END`].
pub const LOG10_P_T_BLEND_TAPER: f64 = 1.0;
/// Highest log10 P where the ideal gas may contribute: at log T = 2.10 the table's H density
/// departs from the ideal value by 0.05 % at log P = 6 (0.4 % at 7, 6 % at 8); above 1 bar the
/// non-ideality, amplified by the narrow low-T blend, spoils c_p by several per cent.
pub const LOG10_P_IDEAL_MAX: f64 = 6.0;
/// Largest Saha ionisation fraction of H for which the ion-free ideal gas is used.
pub const IONISATION_MAX: f64 = 1e-3;
/// log10 T of the table node (at log P = 4) where the ideal gas entropy is matched to the
/// table, per species: ≈ 660 K, where rotation is fully excited, vibration frozen and H₂
/// undissociated, so the ideal model is at its best.
pub const LOG10_T_S_MATCH: f64 = 2.82;

/// The SCvH95 EOS with its ideal-gas extension. Immutable, `Send + Sync`; cloning shares the
/// parsed tables.
#[derive(Debug, Clone)]
pub struct Scvh95 {
    tables: Arc<Tables>,
    opts: Scvh95Options,
}

impl Scvh95 {
    /// Verifies the embedded tables' checksums, parses them and builds the interpolants
    /// (≈ 20 ms in a release build; ≈ 13 MB of interpolation coefficients). Default options.
    pub fn new() -> Result<Self, EosError> {
        Self::with_options(Scvh95Options::default())
    }

    /// As [`Scvh95::new`] with the given options.
    pub fn with_options(opts: Scvh95Options) -> Result<Self, EosError> {
        Ok(Self {
            tables: Arc::new(Tables::load()?),
            opts,
        })
    }

    /// The same tables with other options (cheap: shares the parsed tables).
    pub fn with_shared_tables(&self, opts: Scvh95Options) -> Self {
        Self {
            tables: Arc::clone(&self.tables),
            opts,
        }
    }

    /// The options.
    pub fn options(&self) -> Scvh95Options {
        self.opts
    }

    /// Entropy offsets (table − ideal) of the H and He ideal gases \[erg g⁻¹ K⁻¹\].
    pub fn ideal_entropy_offsets(&self) -> (f64, f64) {
        (self.tables.s_offset_h, self.tables.s_offset_he)
    }

    /// [`Eos::eval_rho_t`] with ρ \[g cm⁻³\] and T \[K\] given linearly; rejects ρ ≤ 0, T ≤ 0 and
    /// non-finite values with [`EosError::InvalidInput`].
    pub fn eval_rho_t_cgs(
        &self,
        comp: &Composition,
        rho_cgs: f64,
        t_k: f64,
    ) -> Result<EosState, EosError> {
        for (what, value) in [("rho", rho_cgs), ("t", t_k)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(EosError::InvalidInput {
                    eos: ID,
                    what,
                    value,
                });
            }
        }
        self.eval_rho_t(comp, rho_cgs.ln(), t_k.ln())
    }

    fn out_of_domain(&self, log_p: f64, log_t: f64, y: f64, reason: String) -> EosError {
        EosError::OutOfDomain {
            eos: ID,
            log10_p: log_p,
            log10_t: log_t,
            y,
            reason,
        }
    }
}

impl Eos for Scvh95 {
    fn id(&self) -> &'static str {
        ID
    }

    fn eval_pt(&self, comp: &Composition, ln_p: f64, ln_t: f64) -> Result<EosState, EosError> {
        for (what, value) in [("ln_p", ln_p), ("ln_t", ln_t)] {
            if !value.is_finite() {
                return Err(EosError::InvalidInput {
                    eos: ID,
                    what,
                    value,
                });
            }
        }
        self.state(comp, ln_p, ln_t)
    }

    /// Safeguarded Newton on ln P with the exact ∂ln ρ/∂ln P, started from the ideal gas with
    /// the composition's molecular μ; a step that leaves the domain is halved (up to 30 times)
    /// before giving up.
    fn eval_rho_t(&self, comp: &Composition, ln_rho: f64, ln_t: f64) -> Result<EosState, EosError> {
        for (what, value) in [("ln_rho", ln_rho), ("ln_t", ln_t)] {
            if !value.is_finite() {
                return Err(EosError::InvalidInput {
                    eos: ID,
                    what,
                    value,
                });
            }
        }
        let fail = |reason: String| EosError::Inversion {
            eos: ID,
            log10_rho: ln_rho / LN_10,
            log10_t: ln_t / LN_10,
            reason,
        };
        let mu0 = ideal::mu_molecular(comp.x, comp.y, comp.z, 4.0);
        let mut ln_p = ln_rho + ln_t + (K_BOLTZMANN_CGS / (mu0 * M_U_CGS)).ln();
        let mut st = self.eval_pt(comp, ln_p, ln_t)?;
        for _ in 0..50 {
            let f = st.ln_rho.val - ln_rho;
            if f.abs() < 1e-11 {
                return Ok(st);
            }
            let d = st.ln_rho.d_ln_p;
            if !(d.is_finite() && d > 0.0) {
                return Err(fail(format!("d ln rho / d ln P = {d} is not positive")));
            }
            let mut step = (-f / d).clamp(-3.0, 3.0);
            let mut next = None;
            for _ in 0..30 {
                match self.eval_pt(comp, ln_p + step, ln_t) {
                    Ok(s) => {
                        next = Some(s);
                        break;
                    }
                    Err(_) => step *= 0.5,
                }
            }
            let Some(s) = next else {
                return Err(fail(format!(
                    "Newton step from log10 P = {:.4} leaves the domain",
                    ln_p / LN_10
                )));
            };
            ln_p += step;
            st = s;
        }
        Err(fail("Newton did not converge in 50 iterations".into()))
    }
}
