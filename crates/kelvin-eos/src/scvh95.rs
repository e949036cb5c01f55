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

pub(crate) mod grid;
pub mod parse;

pub use parse::{parse_rho_crit, parse_table, CoexistencePoint, Isotherm, RawTable};

use crate::dual::D2;
use crate::ideal::{self, IdealSpecies};
use grid::{slopes_2d, BuildOptions, FieldSpec, MultiGrid, Sample, LANES};

/// The SCvH interpolants form their cells' coefficients per tile of 8 × 8 cells on first use:
/// a track touches a fraction of the (log T, log P) plane, and a process then neither forms
/// nor pages in the rest (≈ 13 MB formed at once).
const LAZY: BuildOptions = BuildOptions {
    window: None,
    lazy_tile_shift: Some(3),
};
use kelvin_api::constants::{K_BOLTZMANN_CGS, M_HELIUM_CGS, M_HYDROGEN_CGS, M_U_CGS};
use kelvin_api::{Composition, Dpt, Eos, EosError, EosState};
use parse::*;
use sha2::{Digest, Sha256};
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

/// Share of the particle (or electron) total below which a component is left out of the
/// mixing entropy (its contribution is then below 10⁻⁸ of the total).
const MIX_NEGLIGIBLE: f64 = 1e-10;
/// Free electrons per nucleus below which a component's electrons are not counted in the
/// mixing entropy, ramped in smoothly (C²) up to twice this value. The tables print the
/// concentrations to 6 digits, so 1 − X(H2) − X(H) carries rounding residues up to ~5·10⁻⁶
/// that are not electrons; x ln x of such residues would put spurious 1/x terms into the
/// second derivatives (∇_ad partials).
const E_MIX_MIN: f64 = 1e-5;

/// The C² ramp of [`E_MIX_MIN`] applied to electrons per nucleus `e` with its response
/// derivatives: ẽ = e R((e − e₀)/e₀), R the quintic smoothstep.
fn ramp_electrons(e: Dpt, ep: Dpt, et: Dpt) -> (Dpt, Dpt, Dpt) {
    if e.val <= E_MIX_MIN {
        // R = R' = R'' = 0: no electrons are counted (the mixing entropy skips components
        // without a positive number).
        return (Dpt::default(), Dpt::default(), Dpt::default());
    }
    let (r, dr, ddr) = smootherstep(e.val, E_MIX_MIN, E_MIX_MIN);
    if r == 1.0 {
        return (e, ep, et);
    }
    // f(e) = e R(e): f' = R + e R', f'' = 2 R' + e R''
    let f = e.val * r;
    let f1 = r + e.val * dr;
    let f2 = 2.0 * dr + e.val * ddr;
    let out = dpt(f, f1 * e.d_ln_p, f1 * e.d_ln_t);
    let resp = |q: Dpt| {
        dpt(
            f1 * q.val,
            f2 * e.d_ln_p * q.val + f1 * q.d_ln_p,
            f2 * e.d_ln_t * q.val + f1 * q.d_ln_t,
        )
    };
    (out, resp(ep), resp(et))
}

/// How the metals Z enter the SCvH (H/He-only) tables.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum MetalTreatment {
    /// Metals counted as helium, Y_eff = 1 − X (MESA r7623 in the SCvH region; shared
    /// docs/physics-params.md §5a). The default.
    AsHelium,
    /// Metals as a third additive-volume component, a Noble–Abel gas
    /// ([`crate::ideal::noble_abel`]) of molecular weight `mu_z` \[m_u\] and limiting density
    /// `rho0_cgs` \[g cm⁻³\], with its particles in the ideal entropy of mixing.
    AdditiveVolume {
        /// Molecular weight \[m_u\].
        mu_z: f64,
        /// Limiting (close-packed) density \[g cm⁻³\].
        rho0_cgs: f64,
    },
}

impl MetalTreatment {
    /// [`MetalTreatment::AdditiveVolume`] with water-like metals: μ_Z = 18.015 and
    /// ρ₀ = 2 g cm⁻³ (of the order of compressed water at 10–100 GPa). A rough model.
    pub const fn water_like() -> Self {
        Self::AdditiveVolume {
            mu_z: 18.015,
            rho0_cgs: 2.0,
        }
    }
}

/// Treatment of hydrogen's plasma phase transition (SCvH95 README §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PptTreatment {
    /// Phase-1/phase-2 tables on either side of the transition pressure, as the SCvH README
    /// §3 describes for applications that want the first-order transition.
    PhaseTables,
    /// `H_TAB_I` everywhere, smooth across the PPT region (the default: MESA's choice, and C¹).
    Smoothed,
}

/// Options of [`Scvh95`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scvh95Options {
    /// Metals. Default [`MetalTreatment::AsHelium`].
    pub metals: MetalTreatment,
    /// PPT. Default [`PptTreatment::Smoothed`].
    pub ppt: PptTreatment,
}

impl Default for Scvh95Options {
    fn default() -> Self {
        Self {
            metals: MetalTreatment::AsHelium,
            ppt: PptTreatment::Smoothed,
        }
    }
}

/// Which hydrogen table a point uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HydrogenTable {
    /// `H_TAB_I.A`.
    Interpolated,
    /// `H_TAB_P1.A` (low-density phase).
    Phase1,
    /// `H_TAB_P2.A` (high-density phase).
    Phase2,
}

/// Particles and free electrons per nucleus from the two concentration columns.
/// Hydrogen (concentrations per particle, electrons included, as SCvH95 define them):
/// N/N_p = 2/(1 + X_H + 3 X_H2), N_e/N_p = (1 − X_H2 − X_H)/(1 + X_H + 3 X_H2).
/// Helium: N/N_α = 3/(1 + 2 X_He + X_He+), N_e/N_α = (2 − 2 X_He − X_He+)/(1 + 2 X_He + X_He+).
fn counts(is_h: bool, x_mol: f64, x_atom: f64) -> (f64, f64) {
    if is_h {
        let d = 1.0 + x_atom + 3.0 * x_mol;
        (2.0 / d, (1.0 - x_mol - x_atom).max(0.0) / d)
    } else {
        let d = 1.0 + 2.0 * x_mol + x_atom;
        (3.0 / d, (2.0 - 2.0 * x_mol - x_atom).max(0.0) / d)
    }
}

// Field indices of the per-species grid: the fields evaluated with their gradient first
// (`F_LRHO..NFD`), then those needed as values only.
const F_LRHO: usize = 0;
const F_LS: usize = 1;
const F_LU: usize = 2;
const F_DST: usize = 3;
const F_DSP: usize = 4;
const F_A: usize = 5;
const F_E: usize = 6;
const F_DAT: usize = 7;
const F_DAP: usize = 8;
const F_DET: usize = 9;
const F_DEP: usize = 10;
const F_DRT: usize = 11;
const F_DRP: usize = 12;
/// Fields per species.
const NF: usize = 13;
/// Fields per species evaluated with their gradient.
const NFD: usize = 11;
/// Fields of the joint H + He grid (`H_TAB_I` and `HE_TAB_I` share their (log T, log P)
/// grid): `[H gradient fields | He gradient fields | H value fields | He value fields]`.
const NF2: usize = 2 * NF;
/// Gradient fields of the joint grid.
const NFD2: usize = 2 * NFD;
/// Chunks of [`grid::LANES`] fields of a single-species grid (13 fields, padded to 16), and
/// the chunks evaluated with their gradient (fields 0..12 ⊇ the 11 gradient fields).
const NCH1: usize = NF.div_ceil(LANES);
const NCHD1: usize = NFD.div_ceil(LANES);
/// The same for the joint grid (26 fields padded to 28; gradients for fields 0..24).
const NCH2: usize = NF2.div_ceil(LANES);
const NCHD2: usize = NFD2.div_ceil(LANES);

/// One species table on its own grid (x = log10 T, y = log10 P).
#[derive(Debug, Clone)]
struct SpeciesTable {
    name: &'static str,
    grid: MultiGrid<NCH1, NCHD1>,
}

/// `H_TAB_I` and `HE_TAB_I` on their common grid: one cell lookup and one set of basis
/// weights serve both species. Coverage group 0 is hydrogen, 1 helium.
#[derive(Debug, Clone)]
struct JointTable {
    grid: MultiGrid<NCH2, NCHD2>,
}

/// How many isotherms (0.08 dex each) below its coolest tabulated node a pressure row is
/// extended ([`extend_cold_dense`]): from log T 3.62 down to 2.98 above log P 11.41.
pub const COLD_DENSE_EXTENSION_ISOTHERMS: usize = 8;

/// Rows above this log P [dyn cm⁻²] are extended by [`extend_cold_dense`]: the ceiling of the
/// SCvH isotherms 2.90 ≤ log T ≤ 3.54.
pub const COLD_DENSE_MIN_LOG10_P: f64 = 11.41;

/// Number of ideal-gas isotherms (0.08 dex apart, log T 2.02 … 1.46) added below the tables'
/// lowest isotherm (log T 2.10) by [`extend_low_t`].
pub const LOW_T_EXTENSION_ISOTHERMS: usize = 8;

/// Highest log10 P of the low-temperature extension at log10 T: 6.0 + 5 (log T − 1.70), i.e.
/// log P 7.6 at log T 2.02, 6.0 at 1.70, 4.8 at 1.46. Where H₂ is an ideal gas to ≈ 1 %:
/// |Z − 1| = |B| P / (R T)² · R T with H₂'s second virial coefficient B ≈ −2, −10 and
/// −35 cm³ mol⁻¹ at 100, 75 and 50 K (the measured values compiled in the literature, e.g.
/// Dymond & Smith, *The Virial Coefficients of Pure Gases and Mixtures*, 1980) reaches 1 % at
/// log P ≈ 7.6, 6.8 and 6.1; helium is more ideal still.
pub fn low_t_extension_max_log10_p(log10_t: f64) -> f64 {
    6.0 + 5.0 * (log10_t - 1.70)
}

/// Linear-extrapolation guard of [`extend_cold_dense`]: the T-dependence of a template row is
/// rescaled by the ratio of the two rows' ∂/∂log T at the coolest tabulated isotherm when that
/// ratio lies in this range; otherwise it is copied unscaled.
const COLD_DENSE_RATIO_RANGE: (f64, f64) = (0.2, 5.0);

/// Fills the ragged high-pressure edge of the SCvH tables toward lower temperature.
///
/// The SCvH95 isotherms up to log T = 3.54 stop at log P = 11.4 while the one at 3.62 reaches
/// 13.6 (their Fig. 18–20: the cold dense fluid is not tabulated), so a cooling sub-Neptune
/// whose envelope base sits above 2.5 × 10¹¹ dyn cm⁻² falls off the table once its base drops
/// below ≈ 4200 K. For each pressure row j above [`COLD_DENSE_MIN_LOG10_P`], every missing node
/// within `max_steps` isotherms below the coolest tabulated one (i₀) takes the temperature
/// dependence of the template row r (the highest row at or below 11.41, tabulated down to
/// log T 2.90) at the same isotherms, rescaled by the ratio of the rows' T-derivative columns
/// at i₀: v(i, j) = v(i₀, j) + ρ_f [v(i, r) − v(i₀, r)], ρ_f = (∂v/∂log T)(i₀, j) /
/// (∂v/∂log T)(i₀, r) (log ρ, log S, log U; T-derivative columns scale by ρ_f, P-derivative
/// columns and the concentrations follow the template difference). Tested on the table
/// itself (row 11.2 as template for row 11.4 from log T 3.62 down to 2.98): log ρ within
/// 0.004 dex, log S within 0.004 dex, where linear extrapolation in log T errs by 0.065 and
/// 0.016 dex. This is an extension of the tables, not SCvH data; a documented choice
/// (docs/decisions.md), and points beyond it stay out of domain.
fn extend_cold_dense(
    y: &[f64],
    nx: usize,
    fields: &mut [Vec<f64>],
    du_dt: &mut [f64],
    du_dp: &mut [f64],
    synthetic: &mut [bool],
    max_steps: usize,
) {
    let ny = y.len();
    let Some(r) = (0..ny).rev().find(|&j| y[j] <= COLD_DENSE_MIN_LOG10_P) else {
        return;
    };
    let ratio = |a: f64, b: f64| {
        let q = a / b;
        if q.is_finite() && (COLD_DENSE_RATIO_RANGE.0..=COLD_DENSE_RATIO_RANGE.1).contains(&q) {
            q
        } else {
            1.0
        }
    };
    // Per row above the ceiling: the coolest isotherm i₀ with a node whose next-hotter node
    // exists too, and the ratios (ρ_ρ, ρ_S, ρ_U) at it. Only the rows above the low-temperature
    // isotherms' common ceiling (log P = 11.4): the gap below log T = 3.62 that envelope bases
    // reach. The ragged edge at log T < 2.9 stays.
    let rows: Vec<Option<(usize, [f64; 3])>> = (0..ny)
        .map(|j| {
            if y[j] <= COLD_DENSE_MIN_LOG10_P {
                return None;
            }
            let i0 = (0..nx.saturating_sub(1)).find(|&i| {
                !fields[F_LRHO][i * ny + j].is_nan() && !fields[F_LRHO][(i + 1) * ny + j].is_nan()
            })?;
            let (n0, r0) = (i0 * ny + j, i0 * ny + r);
            if fields[F_LRHO][r0].is_nan() {
                return None;
            }
            Some((
                i0,
                [
                    ratio(fields[F_DRT][n0], fields[F_DRT][r0]),
                    ratio(fields[F_DST][n0], fields[F_DST][r0]),
                    ratio(du_dt[n0], du_dt[r0]),
                ],
            ))
        })
        .collect();
    // ∂ρ_f/∂log P by differences between neighbouring rows with the same i₀ (central inside,
    // one-sided at the ends), so the P-derivative columns of the extended nodes include the
    // change of the ratio and match the node values' P-dependence.
    let dq = |j: usize, k: usize| -> f64 {
        let Some((i0, q)) = rows[j] else { return 0.0 };
        let nb = |jj: Option<usize>| {
            jj.and_then(|jj| rows.get(jj).copied().flatten())
                .filter(|(i, _)| *i == i0)
                .map(|(_, qq)| (y[jj.unwrap_or(j)], qq[k]))
        };
        match (nb(j.checked_sub(1)), nb(Some(j + 1))) {
            (Some((ya, a)), Some((yb, b))) => (b - a) / (yb - ya),
            (Some((ya, a)), None) => (q[k] - a) / (y[j] - ya),
            (None, Some((yb, b))) => (b - q[k]) / (yb - y[j]),
            (None, None) => 0.0,
        }
    };
    for (j, row) in rows.iter().enumerate() {
        let Some((i0, [rho_r, s_r, u_r])) = *row else {
            continue;
        };
        let (n0, r0) = (i0 * ny + j, i0 * ny + r);
        let (drho_r, ds_r, du_r) = (dq(j, 0), dq(j, 1), dq(j, 2));
        for step in 1..=max_steps.min(i0) {
            let i = i0 - step;
            let (n, nr) = (i * ny + j, i * ny + r);
            if !fields[F_LRHO][n].is_nan() || fields[F_LRHO][nr].is_nan() {
                break;
            }
            // (value field, its T-derivative field, its P-derivative field, ratio)
            for (fv, ft, fp, q, dq) in [
                (F_LRHO, F_DRT, F_DRP, rho_r, drho_r),
                (F_LS, F_DST, F_DSP, s_r, ds_r),
            ] {
                let d = fields[fv][nr] - fields[fv][r0];
                fields[fv][n] = fields[fv][n0] + q * d;
                fields[ft][n] = q * fields[ft][nr];
                fields[fp][n] = fields[fp][n0] + q * (fields[fp][nr] - fields[fp][r0]) + dq * d;
            }
            let d = fields[F_LU][nr] - fields[F_LU][r0];
            fields[F_LU][n] = fields[F_LU][n0] + u_r * d;
            du_dt[n] = u_r * du_dt[nr];
            du_dp[n] = du_dp[n0] + u_r * (du_dp[nr] - du_dp[r0]) + du_r * d;
            for f in [F_A, F_E] {
                fields[f][n] = fields[f][n0] + (fields[f][nr] - fields[f][r0]);
            }
            synthetic[n] = true;
        }
    }
}

/// Adds [`LOW_T_EXTENSION_ISOTHERMS`] isotherms below the tables' lowest one (log T₀ = 2.10),
/// up to [`low_t_extension_max_log10_p`]: the ideal gas of [`crate::ideal`] (H₂ as an
/// equilibrium ortho/para rigid rotor, so the freeze-out of rotation below ≈ 100 K is part of
/// it; He monatomic) with the table's departure from it at T₀ carried along each isobar:
/// f(P, T) = f_id(P, T) + [f_tab(P, T₀) − f_id(P, T₀)] for ln ρ, s, u and the particle number,
/// and the matching columns (∂/∂ln T from the ideal gas; ∂/∂ln P from the ideal gas plus the
/// P-derivative of the departure). At T₀ the table is unchanged; the Hermite interpolant is
/// C¹ across it (node values and slopes of both sides), and no weight-blend amplifies the
/// small non-ideality. Returns the new (x, fields, du_dt, du_dp, synthetic) arrays with the
/// added isotherms first; the tabulated nodes are copied bit for bit.
#[allow(clippy::type_complexity)]
fn extend_low_t(
    is_h: bool,
    x: &[f64],
    y: &[f64],
    fields: &[Vec<f64>],
    du_dt: &[f64],
    du_dp: &[f64],
) -> (Vec<f64>, Vec<Vec<f64>>, Vec<f64>, Vec<f64>, Vec<bool>) {
    let (nx, ny) = (x.len(), y.len());
    let add = if x
        .first()
        .is_some_and(|&t| (t - LOG10_T_TABLE_MIN).abs() < 1e-9)
    {
        LOW_T_EXTENSION_ISOTHERMS
    } else {
        0
    };
    let step = 0.08;
    let mut xn: Vec<f64> = (0..add)
        .map(|k| LOG10_T_TABLE_MIN - step * (add - k) as f64)
        .collect();
    xn.extend_from_slice(x);
    let nn = (nx + add) * ny;
    let mut fl = vec![vec![f64::NAN; nn]; NF];
    let mut ut = vec![f64::NAN; nn];
    let mut up = vec![f64::NAN; nn];
    for (f, src) in fields.iter().enumerate() {
        fl[f][add * ny..].copy_from_slice(src);
    }
    ut[add * ny..].copy_from_slice(du_dt);
    up[add * ny..].copy_from_slice(du_dp);
    let ideal_fn = |lp: f64, lt: f64| {
        if is_h {
            ideal::hydrogen(lp * LN_10, lt * LN_10)
        } else {
            ideal::helium(lp * LN_10, lt * LN_10)
        }
    };
    let t0 = LOG10_T_TABLE_MIN;
    for (j, &lp) in y.iter().enumerate() {
        let n0 = j; // the tabulated isotherm T₀ is x[0] of the input
        if add == 0 || fields[F_LRHO][n0].is_nan() {
            continue;
        }
        let id0 = ideal_fn(lp, t0);
        let s0 = 10f64.powf(fields[F_LS][n0]);
        let u0 = 10f64.powf(fields[F_LU][n0]);
        // Departures of the table from the ideal gas at T₀ and their ln P derivatives.
        let d_lrho = fields[F_LRHO][n0] * LN_10 - id0.ln_rho.v;
        let d_lrho_p = fields[F_DRP][n0] - id0.ln_rho.p;
        let d_s = s0 - id0.s.v;
        let d_s_p = s0 * fields[F_DSP][n0] - id0.s.p;
        let d_u = u0 - id0.u.v;
        let d_u_p = u0 * du_dp[n0] - id0.u.p;
        let d_a = fields[F_A][n0] - id0.particles_per_nucleus.v;
        for (k, &lt) in xn.iter().enumerate().take(add) {
            if lp > low_t_extension_max_log10_p(lt) + 1e-9 {
                continue;
            }
            let id = ideal_fn(lp, lt);
            let (s, u) = (id.s.v + d_s, id.u.v + d_u);
            if !(s > 0.0 && u > 0.0) {
                continue;
            }
            let n = k * ny + j;
            fl[F_LRHO][n] = (id.ln_rho.v + d_lrho) / LN_10;
            fl[F_DRT][n] = id.ln_rho.t;
            fl[F_DRP][n] = id.ln_rho.p + d_lrho_p;
            fl[F_LS][n] = s.log10();
            fl[F_DST][n] = id.s.t / s;
            fl[F_DSP][n] = (id.s.p + d_s_p) / s;
            fl[F_LU][n] = u.log10();
            ut[n] = id.u.t / u;
            up[n] = (id.u.p + d_u_p) / u;
            fl[F_A][n] = id.particles_per_nucleus.v + d_a;
            fl[F_E][n] = fields[F_E][n0];
        }
    }
    let synthetic = (0..nn)
        .map(|n| n < add * ny && !fl[F_LRHO][n].is_nan())
        .collect();
    (xn, fl, ut, up, synthetic)
}

/// The fields of one species at the grid nodes, before the interpolant is built.
struct SpeciesFields {
    name: &'static str,
    x: Vec<f64>,
    y: Vec<f64>,
    fields: Vec<Vec<f64>>,
    du_dt: Vec<f64>,
    du_dp: Vec<f64>,
    /// Per node: true where the value comes from an extension, not the table.
    synthetic: Vec<bool>,
}

impl SpeciesFields {
    fn build(name: &'static str, raw: &RawTable, is_h: bool) -> Self {
        let nx = raw.isotherms.len();
        let ny = raw
            .isotherms
            .iter()
            .map(|i| i.rows.len())
            .max()
            .unwrap_or(0);
        let x: Vec<f64> = raw.isotherms.iter().map(|i| i.log10_t).collect();
        let y: Vec<f64> = (0..ny)
            .map(|j| raw.log10_p_first + raw.log10_p_step * j as f64)
            .collect();
        let mut fields = vec![vec![f64::NAN; nx * ny]; NF];
        for (i, iso) in raw.isotherms.iter().enumerate() {
            for (j, r) in iso.rows.iter().enumerate() {
                let n = i * ny + j;
                let (a, e) = counts(is_h, r[COL_X_MOL], r[COL_X_ATOM]);
                fields[F_LRHO][n] = r[COL_LOG_RHO];
                fields[F_LS][n] = r[COL_LOG_S];
                fields[F_LU][n] = r[COL_LOG_U];
                fields[F_DRT][n] = r[COL_DRHO_DT];
                fields[F_DRP][n] = r[COL_DRHO_DP];
                fields[F_DST][n] = r[COL_DS_DT];
                fields[F_DSP][n] = r[COL_DS_DP];
                fields[F_A][n] = a;
                fields[F_E][n] = e;
            }
        }
        // d log U / d log T|P and d log U / d log P|T from du = T ds + (P/ρ) d ln ρ with the
        // tabulated ρ and S derivatives (SCvH95 give no U derivative columns).
        let mut du_dt = vec![f64::NAN; nx * ny];
        let mut du_dp = vec![f64::NAN; nx * ny];
        for (i, iso) in raw.isotherms.iter().enumerate() {
            for (j, r) in iso.rows.iter().enumerate() {
                let n = i * ny + j;
                let t = 10f64.powf(iso.log10_t);
                let ts = t * 10f64.powf(r[COL_LOG_S]);
                let p_rho = 10f64.powf(r[COL_LOG_P] - r[COL_LOG_RHO]);
                let u = 10f64.powf(r[COL_LOG_U]);
                du_dt[n] = (ts * r[COL_DS_DT] + p_rho * r[COL_DRHO_DT]) / u;
                du_dp[n] = (ts * r[COL_DS_DP] + p_rho * r[COL_DRHO_DP]) / u;
            }
        }
        let (x, mut fields, mut du_dt, mut du_dp, mut synthetic) =
            extend_low_t(is_h, &x, &y, &fields, &du_dt, &du_dp);
        let nx = x.len();
        extend_cold_dense(
            &y,
            nx,
            &mut fields,
            &mut du_dt,
            &mut du_dp,
            &mut synthetic,
            COLD_DENSE_EXTENSION_ISOTHERMS,
        );
        // The concentrations have no derivative columns: their node slopes (the same ones the
        // interpolant of a, e uses) become fields of their own, so the response functions get
        // C¹ mixing-entropy derivatives.
        fields[F_DAT] = slopes_2d(&x, &y, &fields[F_A], 0);
        fields[F_DAP] = slopes_2d(&x, &y, &fields[F_A], 1);
        fields[F_DET] = slopes_2d(&x, &y, &fields[F_E], 0);
        fields[F_DEP] = slopes_2d(&x, &y, &fields[F_E], 1);
        // log ρ, log S and log U are Hermite-interpolated with their tabulated derivatives as
        // node slopes, so the exact partials of ρ, s, u equal the table's derivative columns at
        // the nodes (three-point slopes would smear the sharp H2-dissociation features across
        // the 0.08-dex isotherm spacing).
        SpeciesFields {
            name,
            x,
            y,
            fields,
            du_dt,
            du_dp,
            synthetic,
        }
    }

    /// Table share of each node: 1 tabulated, 0 extension, NaN no entry.
    fn table_share(&self) -> Vec<f64> {
        self.fields[F_LRHO]
            .iter()
            .zip(&self.synthetic)
            .map(|(v, &syn)| match (v.is_nan(), syn) {
                (true, _) => f64::NAN,
                (false, true) => 0.0,
                (false, false) => 1.0,
            })
            .collect()
    }

    /// Field `f` with its node slopes: log ρ, log S and log U are Hermite-interpolated with
    /// their tabulated derivatives as node slopes, so the exact partials of ρ, s, u equal the
    /// table's derivative columns at the nodes (three-point slopes would smear the sharp
    /// H2-dissociation features across the 0.08-dex isotherm spacing).
    fn spec(&self, f: usize) -> FieldSpec<'_> {
        let fl = &self.fields;
        FieldSpec {
            values: &fl[f],
            slopes: match f {
                F_LRHO => Some((&fl[F_DRT][..], &fl[F_DRP][..])),
                F_LS => Some((&fl[F_DST][..], &fl[F_DSP][..])),
                F_LU => Some((&self.du_dt[..], &self.du_dp[..])),
                _ => None,
            },
        }
    }

    fn grid_error(&self, e: impl std::fmt::Display) -> EosError {
        EosError::Table {
            table: self.name.to_string(),
            line: 0,
            reason: format!("grid: {e}"),
        }
    }
}

impl SpeciesTable {
    fn build(name: &'static str, raw: &RawTable, is_h: bool) -> Result<Self, EosError> {
        let sf = SpeciesFields::build(name, raw, is_h);
        let mut spec: Vec<FieldSpec> = (0..NF).map(|f| sf.spec(f)).collect();
        let share = sf.table_share();
        let zeros = vec![0.0; share.len()];
        spec.push(share_spec(&share, &zeros));
        let grid = MultiGrid::build(sf.x.clone(), sf.y.clone(), &spec, &[0; NF + 1], &LAZY)
            .map_err(|e| sf.grid_error(e))?;
        Ok(Self { name, grid })
    }

    #[inline]
    fn sample(&self, log_t: f64, log_p: f64) -> Option<Sample<NCH1, NCHD1>> {
        let mut q = Sample::default();
        (self.grid.eval(log_t, log_p, &mut q)? == 1).then_some(q)
    }
}

/// The table-share field: node values 1 (tabulated) / 0 (extension) with zero node slopes,
/// so the Hermite interpolant is a convex combination of them, 1 in a fully tabulated cell
/// and 0 in a fully extended one.
fn share_spec<'a>(share: &'a [f64], zeros: &'a [f64]) -> FieldSpec<'a> {
    FieldSpec {
        values: share,
        slopes: Some((zeros, zeros)),
    }
}

/// Index in the joint grid of field `f` of species `s` (0 = H, 1 = He).
const fn joint_index(s: usize, f: usize) -> usize {
    if f < NFD {
        s * NFD + f
    } else {
        NFD2 + s * (NF - NFD) + (f - NFD)
    }
}

impl JointTable {
    fn build(h: &RawTable, he: &RawTable) -> Result<Self, EosError> {
        let h = SpeciesFields::build(H_I_NAME, h, true);
        let he = SpeciesFields::build(HE_NAME, he, false);
        if h.x != he.x || h.y != he.y {
            return Err(he.grid_error(format!(
                "the (log T, log P) grid differs from that of {}",
                h.name
            )));
        }
        let mut spec = Vec::with_capacity(NF2);
        let mut group = [0u8; NF2];
        for (k, gk) in group.iter_mut().enumerate() {
            // The inverse of `joint_index`.
            let (s, f) = if k < NFD2 {
                (k / NFD, k % NFD)
            } else {
                ((k - NFD2) / (NF - NFD), NFD + (k - NFD2) % (NF - NFD))
            };
            spec.push(if s == 0 { h.spec(f) } else { he.spec(f) });
            *gk = s as u8;
        }
        // Table share: 0 where either species' node is an extension; where hydrogen has no
        // node, helium's (the field belongs to hydrogen's coverage group).
        let share: Vec<f64> = h
            .table_share()
            .iter()
            .zip(he.table_share())
            .map(|(&a, b)| if a.is_nan() { b } else { a.min(b.max(0.0)) })
            .collect();
        let zeros = vec![0.0; share.len()];
        spec.push(share_spec(&share, &zeros));
        let mut group = group.to_vec();
        group.push(0);
        let grid = MultiGrid::build(h.x.clone(), h.y.clone(), &spec, &group, &LAZY)
            .map_err(|e| h.grid_error(e))?;
        Ok(Self { grid })
    }
}

/// The joint interpolant of `H_TAB_I.A` and `HE_TAB_I.A`, laid out ahead of time by
/// [`JointTable::build`] and `MultiGrid::to_bytes` ([`joint_grid_bytes`]) and read in place:
/// a process neither parses those two tables nor forms their node slopes (≈ 70 M
/// instructions and 5 MB of heap a start), and reads only the node data of the tiles it
/// forms. The test `embedded_joint_grid_is_the_one_built_from_the_text_tables` checks it
/// byte for byte against the text tables; regenerate it with
/// `cargo run --release -p kelvin-eos --example write_scvh_joint_grid`.
const JOINT_GRID: &[u8] = include_bytes!("../data/scvh95/joint_grid.bin");

/// File name of [`JOINT_GRID`] (for messages).
const JOINT_GRID_NAME: &str = "joint_grid.bin";

impl JointTable {
    fn embedded() -> Result<Self, EosError> {
        let err = |reason: String| EosError::Table {
            table: JOINT_GRID_NAME.to_string(),
            line: 0,
            reason,
        };
        let grid = MultiGrid::from_bytes(JOINT_GRID)
            .map_err(|e| err(format!("embedded layout does not match this build: {e}")))?;
        // The fields this module reads (26 and the table share), in the order of
        // `JointTable::build`: a layout with another count is from another version.
        if grid.fields() != NF2 + 1 {
            return Err(err(format!(
                "embedded layout has {} fields, this build reads {}",
                grid.fields(),
                NF2 + 1
            )));
        }
        Ok(Self { grid })
    }
}

/// The bytes of the joint H/He interpolant built from the embedded text tables (the
/// content of `data/scvh95/joint_grid.bin`, which the library reads at start-up). For the
/// generator example and the test that checks the embedded copy.
#[doc(hidden)]
pub fn joint_grid_bytes() -> Result<Vec<u8>, EosError> {
    let t = JointTable::build(
        &parse_table(H_I_NAME, FILES[0].1)?,
        &parse_table(HE_NAME, FILES[1].1)?,
    )?;
    t.grid.to_bytes().ok_or_else(|| EosError::Table {
        table: JOINT_GRID_NAME.to_string(),
        line: 0,
        reason: "the joint grid kept no node data".to_string(),
    })
}

/// Read access to one species' fields inside a (single or joint) grid sample.
#[derive(Clone, Copy)]
struct View<'a, const NCH: usize, const NCHD: usize> {
    q: &'a Sample<NCH, NCHD>,
    /// Species index (0 in a single-species sample).
    s: usize,
}

impl<const NCH: usize, const NCHD: usize> View<'_, NCH, NCHD> {
    /// (chunk, lane) of field `f`.
    #[inline(always)]
    fn index(&self, f: usize) -> (usize, usize) {
        let k = if NCH == NCH1 {
            f
        } else {
            joint_index(self.s, f)
        };
        (k / LANES, k % LANES)
    }
    #[inline(always)]
    fn f(&self, f: usize) -> f64 {
        let (c, l) = self.index(f);
        self.q.f[c][l]
    }
    /// Share of tabulated (not extended) nodes in the interpolant at this point, in [0, 1].
    #[inline(always)]
    fn table_share(&self) -> f64 {
        let k = if NCH == NCH1 { NF } else { NF2 };
        self.q.f[k / LANES][k % LANES].clamp(0.0, 1.0)
    }
    #[inline(always)]
    fn fx(&self, f: usize) -> f64 {
        let (c, l) = self.index(f);
        self.q.fx[c][l]
    }
    #[inline(always)]
    fn fy(&self, f: usize) -> f64 {
        let (c, l) = self.index(f);
        self.q.fy[c][l]
    }
}

/// A species (or the mixture) in the common representation used for blending and mixing.
/// `*_r` are the response derivatives (from the derivative columns), with their partials.
#[derive(Debug, Clone, Copy, Default)]
struct Sp {
    ln_rho: Dpt,
    s: Dpt,
    u: Dpt,
    /// Free particles per nucleus (electrons included).
    a: Dpt,
    /// Free electrons per nucleus.
    e: Dpt,
    ln_rho_p_r: f64,
    ln_rho_t_r: f64,
    s_p_r: Dpt,
    s_t_r: Dpt,
    a_p_r: Dpt,
    a_t_r: Dpt,
    e_p_r: Dpt,
    e_t_r: Dpt,
}

const fn dpt(val: f64, d_ln_p: f64, d_ln_t: f64) -> Dpt {
    Dpt {
        val,
        d_ln_p,
        d_ln_t,
    }
}

impl Sp {
    /// From a table sample (derivatives per log10 on both axes).
    #[inline]
    fn from_table<const NCH: usize, const NCHD: usize>(q: View<'_, NCH, NCHD>) -> Self {
        let l = 1.0 / LN_10;
        let sv = (q.f(F_LS) * LN_10).exp();
        let uv = (q.f(F_LU) * LN_10).exp();
        let s = dpt(sv, sv * q.fy(F_LS), sv * q.fx(F_LS));
        let resp = |c: usize| {
            dpt(
                sv * q.f(c),
                s.d_ln_p * q.f(c) + sv * q.fy(c) * l,
                s.d_ln_t * q.f(c) + sv * q.fx(c) * l,
            )
        };
        let lin = |c: usize| dpt(q.f(c) * l, q.fy(c) * l * l, q.fx(c) * l * l);
        Self {
            ln_rho: dpt(q.f(F_LRHO) * LN_10, q.fy(F_LRHO), q.fx(F_LRHO)),
            s,
            u: dpt(uv, uv * q.fy(F_LU), uv * q.fx(F_LU)),
            a: dpt(q.f(F_A), q.fy(F_A) * l, q.fx(F_A) * l),
            e: dpt(q.f(F_E), q.fy(F_E) * l, q.fx(F_E) * l),
            ln_rho_p_r: q.f(F_DRP),
            ln_rho_t_r: q.f(F_DRT),
            s_p_r: resp(F_DSP),
            s_t_r: resp(F_DST),
            a_p_r: lin(F_DAP),
            a_t_r: lin(F_DAT),
            e_p_r: lin(F_DEP),
            e_t_r: lin(F_DET),
        }
    }

    /// From an ideal species (exact derivatives), with an entropy offset.
    fn from_ideal(q: &IdealSpecies, s_offset: f64) -> Self {
        let d1 = |x: &D2| dpt(x.v, x.p, x.t);
        let rp = |x: &D2| dpt(x.p, x.pp, x.pt);
        let rt = |x: &D2| dpt(x.t, x.pt, x.tt);
        let mut s = d1(&q.s);
        s.val += s_offset;
        Self {
            ln_rho: d1(&q.ln_rho),
            s,
            u: d1(&q.u),
            a: d1(&q.particles_per_nucleus),
            e: Dpt::default(),
            ln_rho_p_r: q.ln_rho.p,
            ln_rho_t_r: q.ln_rho.t,
            s_p_r: rp(&q.s),
            s_t_r: rt(&q.s),
            a_p_r: rp(&q.particles_per_nucleus),
            a_t_r: rt(&q.particles_per_nucleus),
            e_p_r: Dpt::default(),
            e_t_r: Dpt::default(),
        }
    }

    /// Blend `w·tab + (1 − w)·ide` with the weight's own derivatives carried through.
    fn blend(tab: &Sp, ide: &Sp, w: &D2) -> Sp {
        let v = |a: Dpt, b: Dpt| {
            let d = a.val - b.val;
            dpt(
                w.v * a.val + (1.0 - w.v) * b.val,
                w.v * a.d_ln_p + (1.0 - w.v) * b.d_ln_p + w.p * d,
                w.v * a.d_ln_t + (1.0 - w.v) * b.d_ln_t + w.t * d,
            )
        };
        // Response derivative along P (`along_p`) or T of the blended exact field (qa, qb).
        let r = |ra: Dpt, rb: Dpt, qa: Dpt, qb: Dpt, along_p: bool| {
            let (wd, wdp, wdt) = if along_p {
                (w.p, w.pp, w.pt)
            } else {
                (w.t, w.pt, w.tt)
            };
            let d = qa.val - qb.val;
            dpt(
                w.v * ra.val + (1.0 - w.v) * rb.val + wd * d,
                w.v * ra.d_ln_p
                    + (1.0 - w.v) * rb.d_ln_p
                    + w.p * (ra.val - rb.val)
                    + wdp * d
                    + wd * (qa.d_ln_p - qb.d_ln_p),
                w.v * ra.d_ln_t
                    + (1.0 - w.v) * rb.d_ln_t
                    + w.t * (ra.val - rb.val)
                    + wdt * d
                    + wd * (qa.d_ln_t - qb.d_ln_t),
            )
        };
        let dl = tab.ln_rho.val - ide.ln_rho.val;
        Sp {
            ln_rho: v(tab.ln_rho, ide.ln_rho),
            s: v(tab.s, ide.s),
            u: v(tab.u, ide.u),
            a: v(tab.a, ide.a),
            e: v(tab.e, ide.e),
            ln_rho_p_r: w.v * tab.ln_rho_p_r + (1.0 - w.v) * ide.ln_rho_p_r + w.p * dl,
            ln_rho_t_r: w.v * tab.ln_rho_t_r + (1.0 - w.v) * ide.ln_rho_t_r + w.t * dl,
            s_p_r: r(tab.s_p_r, ide.s_p_r, tab.s, ide.s, true),
            s_t_r: r(tab.s_t_r, ide.s_t_r, tab.s, ide.s, false),
            a_p_r: r(tab.a_p_r, ide.a_p_r, tab.a, ide.a, true),
            a_t_r: r(tab.a_t_r, ide.a_t_r, tab.a, ide.a, false),
            e_p_r: r(tab.e_p_r, ide.e_p_r, tab.e, ide.e, true),
            e_t_r: r(tab.e_t_r, ide.e_t_r, tab.e, ide.e, false),
        }
    }
}

/// One mixture component: mass fraction, mass per nucleus \[g\], state.
#[derive(Debug, Clone, Copy)]
struct Component<'a> {
    mass_frac: f64,
    m_nucleus: f64,
    sp: &'a Sp,
}

/// Ideal mixing function g(n) = N ln N − Σ nᵢ ln nᵢ over `n` (per gram) with its exact
/// partials and those of its response derivatives: returns (g, g_P-response, g_T-response)
/// where the responses use `np_r`, `nt_r` (number derivatives, with partials) and the
/// Hessian ∂²g/∂nᵢ∂nⱼ = 1/N − δᵢⱼ/nᵢ contracted with the exact `n` partials.
fn mixing_g(n: &[Dpt], np_r: &[Dpt], nt_r: &[Dpt]) -> (Dpt, Dpt, Dpt) {
    let total: f64 = n.iter().map(|q| q.val).sum();
    // At most 3 components: a fixed array, no allocation in the hot path.
    let mut keep = [0usize; 3];
    let mut nk = 0;
    for (i, q) in n.iter().enumerate().take(3) {
        if q.val > 0.0 && q.val > MIX_NEGLIGIBLE * total {
            keep[nk] = i;
            nk += 1;
        }
    }
    let keep = &keep[..nk];
    if keep.len() < 2 {
        return (Dpt::default(), Dpt::default(), Dpt::default());
    }
    let nt: f64 = keep.iter().map(|&i| n[i].val).sum();
    let inv_nt = 1.0 / nt;
    let mut g = Dpt::default();
    let mut gp = Dpt::default();
    let mut gt = Dpt::default();
    let sum_p: f64 = keep.iter().map(|&i| n[i].d_ln_p).sum();
    let sum_t: f64 = keep.iter().map(|&i| n[i].d_ln_t).sum();
    let (mean_p, mean_t) = (sum_p * inv_nt, sum_t * inv_nt);
    for &i in keep {
        let inv_n = 1.0 / n[i].val;
        // gᵢ = ∂g/∂nᵢ = ln(N / nᵢ); g = Σ nᵢ gᵢ.
        let gi = (nt * inv_n).ln();
        g.val += n[i].val * gi;
        g.d_ln_p += gi * n[i].d_ln_p;
        g.d_ln_t += gi * n[i].d_ln_t;
        gp.val += gi * np_r[i].val;
        gt.val += gi * nt_r[i].val;
        // ∂gᵢ/∂x = Σⱼ (1/N − δᵢⱼ/nᵢ) ∂nⱼ/∂x = Σ ∂n/∂x / N − ∂nᵢ/∂x / nᵢ
        let gi_p = mean_p - n[i].d_ln_p * inv_n;
        let gi_t = mean_t - n[i].d_ln_t * inv_n;
        gp.d_ln_p += gi_p * np_r[i].val + gi * np_r[i].d_ln_p;
        gp.d_ln_t += gi_t * np_r[i].val + gi * np_r[i].d_ln_t;
        gt.d_ln_p += gi_p * nt_r[i].val + gi * nt_r[i].d_ln_p;
        gt.d_ln_t += gi_t * nt_r[i].val + gi * nt_r[i].d_ln_t;
    }
    (g, gp, gt)
}

/// Additive-volume mixture with the ideal entropy of mixing (SCvH95 §5). Returns the mixture
/// state and the particles per gram (for μ).
fn mix(comps: &[Component]) -> (Sp, f64) {
    let mut out = Sp::default();
    // Volume per gram V = Σ X_k / ρ_k; φ_k = X_k/(ρ_k V).
    let mut x_over_rho = [0.0; 3];
    for (v, c) in x_over_rho.iter_mut().zip(comps) {
        *v = c.mass_frac * (-c.sp.ln_rho.val).exp();
    }
    let vol: f64 = x_over_rho.iter().take(comps.len()).sum();
    for (c, &xr) in comps.iter().zip(&x_over_rho) {
        let phi = xr / vol;
        out.ln_rho.d_ln_p += phi * c.sp.ln_rho.d_ln_p;
        out.ln_rho.d_ln_t += phi * c.sp.ln_rho.d_ln_t;
        out.ln_rho_p_r += phi * c.sp.ln_rho_p_r;
        out.ln_rho_t_r += phi * c.sp.ln_rho_t_r;
        let x = c.mass_frac;
        let add = |acc: &mut Dpt, q: Dpt| {
            acc.val += x * q.val;
            acc.d_ln_p += x * q.d_ln_p;
            acc.d_ln_t += x * q.d_ln_t;
        };
        add(&mut out.s, c.sp.s);
        add(&mut out.u, c.sp.u);
        add(&mut out.s_p_r, c.sp.s_p_r);
        add(&mut out.s_t_r, c.sp.s_t_r);
    }
    out.ln_rho.val = -vol.ln();
    // Numbers per gram: particles n_k = X_k a_k / m_k, electrons ε_k = X_k e_k / m_k.
    let scale = |q: Dpt, f: f64| dpt(q.val * f, q.d_ln_p * f, q.d_ln_t * f);
    let mut n = [Dpt::default(); 3];
    let mut np = [Dpt::default(); 3];
    let mut nt = [Dpt::default(); 3];
    let mut e = [Dpt::default(); 3];
    let mut ep = [Dpt::default(); 3];
    let mut et = [Dpt::default(); 3];
    let k = comps.len().min(3);
    let mut particles = 0.0;
    for (i, c) in comps.iter().take(k).enumerate() {
        let f = c.mass_frac / c.m_nucleus;
        n[i] = scale(c.sp.a, f);
        np[i] = scale(c.sp.a_p_r, f);
        nt[i] = scale(c.sp.a_t_r, f);
        let (ce, cep, cet) = ramp_electrons(c.sp.e, c.sp.e_p_r, c.sp.e_t_r);
        e[i] = scale(ce, f);
        ep[i] = scale(cep, f);
        et[i] = scale(cet, f);
        particles += n[i].val;
    }
    let (g1, g1p, g1t) = mixing_g(&n[..k], &np[..k], &nt[..k]);
    let (g2, g2p, g2t) = mixing_g(&e[..k], &ep[..k], &et[..k]);
    let kb = K_BOLTZMANN_CGS;
    let acc = |a: &mut Dpt, p: Dpt, q: Dpt| {
        a.val += kb * (p.val - q.val);
        a.d_ln_p += kb * (p.d_ln_p - q.d_ln_p);
        a.d_ln_t += kb * (p.d_ln_t - q.d_ln_t);
    };
    acc(&mut out.s, g1, g2);
    acc(&mut out.s_p_r, g1p, g2p);
    acc(&mut out.s_t_r, g1t, g2t);
    (out, particles)
}

/// The quintic smoothstep 6u⁵ − 15u⁴ + 10u³ of u = (x − lo)/width (0 below, 1 above; C²),
/// as (value, d/dx, d²/dx²).
fn smootherstep(x: f64, lo: f64, width: f64) -> (f64, f64, f64) {
    let u = (x - lo) / width;
    if u <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if u >= 1.0 {
        (1.0, 0.0, 0.0)
    } else {
        let v = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        let d = 30.0 * u * u * (1.0 - u) * (1.0 - u) / width;
        let dd = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (width * width);
        (v, d, dd)
    }
}

/// Table weight w = S_p · [1 − (1 − S_t)(1 − S_q)] with S_p = S((log P − 4.0)/0.6),
/// S_t = S((log T − 2.10)/0.16), S_q = S((log P − 5)/1) and S the quintic smoothstep: the
/// low-T blend acts only below 1 bar (above it the table alone is used from log T = 2.10 up,
/// so that e.g. Jupiter's 165 K at 1 bar is pure table), with partials.
fn table_weight(log_p: f64, log_t: f64) -> D2 {
    let l = 1.0 / LN_10;
    let in_p = |(v, d, dd): (f64, f64, f64)| D2 {
        v,
        p: d * l,
        pp: dd * l * l,
        ..D2::default()
    };
    let sp = in_p(smootherstep(log_p, LOG10_P_TABLE_MIN, LOG10_P_BLEND_WIDTH));
    if sp.v == 1.0 && log_p >= LOG10_P_T_BLEND_END {
        // S_p = S_q = 1: w = 1 exactly (its partials are not used where w = 1).
        return D2::constant(1.0);
    }
    let sq = in_p(smootherstep(
        log_p,
        LOG10_P_T_BLEND_END - LOG10_P_T_BLEND_TAPER,
        LOG10_P_T_BLEND_TAPER,
    ));
    let (v, d, dd) = smootherstep(log_t, LOG10_T_TABLE_MIN, LOG10_T_BLEND_WIDTH);
    let st = D2 {
        v,
        t: d * l,
        tt: dd * l * l,
        ..D2::default()
    };
    // 1 − (1 − S_t)(1 − S_q) is exactly 1 when either factor is (no round-off below 1).
    let one = D2::constant(1.0);
    sp * (one - (one - st) * (one - sq))
}

/// The embedded tables, parsed once.
#[derive(Debug)]
struct Tables {
    /// `H_TAB_I` and `HE_TAB_I`.
    h_he: JointTable,
    /// The two PPT phase tables, parsed on first use: only [`PptTreatment::PhaseTables`]
    /// reads them (15 % of the tables' load time otherwise spent at every start).
    h_p1: std::sync::OnceLock<Result<SpeciesTable, EosError>>,
    h_p2: std::sync::OnceLock<Result<SpeciesTable, EosError>>,
    coexistence: Vec<CoexistencePoint>,
    s_offset_h: f64,
    s_offset_he: f64,
}

/// Name of the interpolated hydrogen table.
const H_I_NAME: &str = "H_TAB_I.A";
/// Name of the helium table.
const HE_NAME: &str = "HE_TAB_I.A";

/// The embedded files: (name, text).
const FILES: [(&str, &str); 6] = [
    ("H_TAB_I.A", include_str!("../data/scvh95/H_TAB_I.A")),
    ("HE_TAB_I.A", include_str!("../data/scvh95/HE_TAB_I.A")),
    ("H_TAB_P1.A", include_str!("../data/scvh95/H_TAB_P1.A")),
    ("H_TAB_P2.A", include_str!("../data/scvh95/H_TAB_P2.A")),
    ("RHO_CRIT", include_str!("../data/scvh95/RHO_CRIT")),
    ("README.scvh", include_str!("../data/scvh95/README.scvh")),
];
/// SHA-256 checksums of the embedded SCvH95 tables (`sha256sum` format: digest, two spaces,
/// file name under `data/scvh95/`), checked by the test `embedded_tables_match_their_sha256sums`
/// and recorded in every run's provenance.
pub const SHA256SUMS: &str = include_str!("../data/scvh95/SHA256SUMS");

/// Verifies `files` against a `sha256sum`-format list: every file listed, every hash equal.
pub fn verify_checksums(sums: &str, files: &[(&str, &str)]) -> Result<(), EosError> {
    for (name, text) in files {
        let listed = sums.lines().find_map(|l| {
            let mut it = l.split_whitespace();
            let h = it.next()?;
            let n = it.next()?;
            (n.trim_start_matches('*') == *name).then_some(h)
        });
        let Some(expected) = listed else {
            return Err(EosError::Table {
                table: (*name).to_string(),
                line: 0,
                reason: "not listed in SHA256SUMS".into(),
            });
        };
        let got: String = Sha256::digest(text.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        if !got.eq_ignore_ascii_case(expected) {
            return Err(EosError::Table {
                table: (*name).to_string(),
                line: 0,
                reason: format!("SHA-256 {got} does not match SHA256SUMS ({expected})"),
            });
        }
    }
    Ok(())
}

impl Tables {
    fn load() -> Result<Self, EosError> {
        // The files are compiled into the binary, so their SHA-256 is checked once, by the
        // test `embedded_tables_match_their_sha256sums`, not at every start (3 % of a
        // `kelvin evolve` process).
        let h_he = JointTable::embedded()?;
        let coexistence = parse_rho_crit("RHO_CRIT", FILES[4].1)?;
        let s_offset_h = s_offset(&h_he, 0, ideal::hydrogen)?;
        let s_offset_he = s_offset(&h_he, 1, ideal::helium)?;
        Ok(Self {
            h_he,
            h_p1: std::sync::OnceLock::new(),
            h_p2: std::sync::OnceLock::new(),
            coexistence,
            s_offset_h,
            s_offset_he,
        })
    }

    /// Phase table `H_TAB_P1.A` (`phase` 1) or `H_TAB_P2.A` (2), parsed on first use.
    fn phase_table(&self, phase: usize) -> Result<&SpeciesTable, EosError> {
        let (cell, name, file) = if phase == 1 {
            (&self.h_p1, "H_TAB_P1.A", FILES[2].1)
        } else {
            (&self.h_p2, "H_TAB_P2.A", FILES[3].1)
        };
        cell.get_or_init(|| SpeciesTable::build(name, &parse_table(name, file)?, true))
            .as_ref()
            .map_err(Clone::clone)
    }
}

/// Table entropy minus ideal entropy at (log P, log T) = (4.0, [`LOG10_T_S_MATCH`]), for
/// species `sp` (0 = H, 1 = He) of the joint table.
fn s_offset(
    table: &JointTable,
    sp: usize,
    ideal_fn: impl Fn(f64, f64) -> IdealSpecies,
) -> Result<f64, EosError> {
    let (lp, lt) = (LOG10_P_TABLE_MIN, LOG10_T_S_MATCH);
    let mut q = Sample::default();
    let mask = table.grid.eval(lt, lp, &mut q).unwrap_or(0);
    if mask & (1 << sp) == 0 {
        return Err(EosError::Table {
            table: [H_I_NAME, HE_NAME][sp].to_string(),
            line: 0,
            reason: format!("no entry at log P = {lp}, log T = {lt} for the entropy match"),
        });
    }
    let ide = ideal_fn(lp * LN_10, lt * LN_10);
    Ok(10f64.powf(View { q: &q, s: sp }.f(F_LS)) - ide.s.v)
}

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

    /// The PPT transition pressure log10 P at log10 T (README §3): 11.75 at and above the
    /// critical log T = 4.18, linear interpolation in `RHO_CRIT` below; `None` outside
    /// 3.54 ≤ log T < 4.82.
    pub fn ppt_transition_log10_p(&self, log10_t: f64) -> Option<f64> {
        let c = &self.tables.coexistence;
        if !(3.54..4.82).contains(&log10_t) {
            return None;
        }
        if log10_t >= 4.18 {
            return Some(11.75);
        }
        let k = c.windows(2).position(|w| log10_t <= w[1].log10_t)?;
        let (a, b) = (c[k], c[k + 1]);
        let f = (log10_t - a.log10_t) / (b.log10_t - a.log10_t);
        Some(a.log10_p + f * (b.log10_p - a.log10_p))
    }

    /// Which hydrogen table (log10 T, log10 P) uses under the current options.
    pub fn hydrogen_table(&self, log10_t: f64, log10_p: f64) -> HydrogenTable {
        if self.opts.ppt == PptTreatment::PhaseTables && log10_p > 10.5 && log10_p < 14.1 {
            if let Some(pt) = self.ppt_transition_log10_p(log10_t) {
                return if log10_p < pt {
                    HydrogenTable::Phase1
                } else {
                    HydrogenTable::Phase2
                };
            }
        }
        HydrogenTable::Interpolated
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

    /// The H/He(/Z) state at (ln P, ln T).
    fn state(&self, comp: &Composition, ln_p: f64, ln_t: f64) -> Result<EosState, EosError> {
        check_composition(comp)?;
        let log_p = ln_p / LN_10;
        let log_t = ln_t / LN_10;
        let (y_he, z_sep) = match self.opts.metals {
            MetalTreatment::AsHelium => (comp.y + comp.z, 0.0),
            MetalTreatment::AdditiveVolume { .. } => (comp.y, comp.z),
        };
        if !(LOG10_T_MIN..=LOG10_T_MAX).contains(&log_t) {
            return Err(self.out_of_domain(
                log_p,
                log_t,
                y_he,
                format!("log T outside [{LOG10_T_MIN}, {LOG10_T_MAX}]"),
            ));
        }
        let w = table_weight(log_p, log_t);
        let use_table = w.v > 0.0;
        let use_ideal = w.v < 1.0;
        if use_ideal {
            if log_p > LOG10_P_IDEAL_MAX {
                return Err(self.out_of_domain(
                    log_p,
                    log_t,
                    y_he,
                    format!(
                        "log P > {LOG10_P_IDEAL_MAX} outside the tables, where the ideal-gas \
                         extension is not valid"
                    ),
                ));
            }
            let x_e = ideal::h_ionisation_estimate(ln_p, ln_t);
            if x_e > IONISATION_MAX {
                return Err(self.out_of_domain(
                    log_p,
                    log_t,
                    y_he,
                    format!(
                        "below the tables' pressure range and hot: Saha H ionisation {x_e:.2e} > \
                         {IONISATION_MAX:e}, and the ideal-gas extension has no ions"
                    ),
                ));
            }
        }
        let outside = |name: &str| {
            let edge = if log_t < LOG10_T_TABLE_MIN {
                format!(
                    "below the tables' lowest isotherm (log T {LOG10_T_TABLE_MIN}) the ideal-gas \
                     extension reaches only log P ≤ {:.2} here",
                    low_t_extension_max_log10_p(log_t)
                )
            } else if log_p > COLD_DENSE_MIN_LOG10_P {
                format!(
                    "above log P {COLD_DENSE_MIN_LOG10_P} the cold dense extension reaches only \
                     {COLD_DENSE_EXTENSION_ISOTHERMS} isotherms (0.08 dex) below the coolest \
                     tabulated one"
                )
            } else {
                "above the isotherm's maximum pressure, or outside its range".to_string()
            };
            self.out_of_domain(log_p, log_t, y_he, format!("outside table {name} ({edge})"))
        };
        let mut h = Sp::default();
        let mut he = Sp::default();
        // Share of the table part that is SCvH data (not the low-T or cold dense extension).
        let mut share: f64 = 1.0;
        let need_h = comp.x > 0.0;
        let need_he = y_he > 0.0;
        if use_table {
            let h_table = if need_h {
                self.hydrogen_table(log_t, log_p)
            } else {
                HydrogenTable::Interpolated
            };
            let mut q = Sample::default();
            let mut mask = 0;
            if need_he || h_table == HydrogenTable::Interpolated {
                mask = self
                    .tables
                    .h_he
                    .grid
                    .eval(log_t, log_p, &mut q)
                    .unwrap_or(0);
            }
            if need_h {
                let single = match h_table {
                    HydrogenTable::Interpolated => None,
                    HydrogenTable::Phase1 => Some(self.tables.phase_table(1)?),
                    HydrogenTable::Phase2 => Some(self.tables.phase_table(2)?),
                };
                h = match single {
                    None if mask & 1 != 0 => {
                        let v = View { q: &q, s: 0 };
                        share = share.min(v.table_share());
                        Sp::from_table(v)
                    }
                    None => return Err(outside(H_I_NAME)),
                    Some(t) => {
                        let qh = t.sample(log_t, log_p).ok_or_else(|| outside(t.name))?;
                        let v = View { q: &qh, s: 0 };
                        share = share.min(v.table_share());
                        Sp::from_table(v)
                    }
                };
            }
            if need_he {
                if mask & 2 == 0 {
                    return Err(outside(HE_NAME));
                }
                let v = View { q: &q, s: 1 };
                if mask & 1 != 0 {
                    share = share.min(v.table_share());
                }
                he = Sp::from_table(v);
            }
        }
        if use_ideal {
            if need_h {
                let hi = Sp::from_ideal(&ideal::hydrogen(ln_p, ln_t), self.tables.s_offset_h);
                h = if use_table {
                    Sp::blend(&h, &hi, &w)
                } else {
                    hi
                };
            }
            if need_he {
                let hei = Sp::from_ideal(&ideal::helium(ln_p, ln_t), self.tables.s_offset_he);
                he = if use_table {
                    Sp::blend(&he, &hei, &w)
                } else {
                    hei
                };
            }
        }
        let z_state;
        let mut comps = [Component {
            mass_frac: 0.0,
            m_nucleus: 1.0,
            sp: &h,
        }; 3];
        let mut nc = 0;
        if need_h {
            comps[nc] = Component {
                mass_frac: comp.x,
                m_nucleus: M_HYDROGEN_CGS,
                sp: &h,
            };
            nc += 1;
        }
        if need_he {
            comps[nc] = Component {
                mass_frac: y_he,
                m_nucleus: M_HELIUM_CGS,
                sp: &he,
            };
            nc += 1;
        }
        if let MetalTreatment::AdditiveVolume { mu_z, rho0_cgs } = self.opts.metals {
            if z_sep > 0.0 {
                z_state = Sp::from_ideal(&ideal::noble_abel(ln_p, ln_t, mu_z, rho0_cgs), 0.0);
                comps[nc] = Component {
                    mass_frac: z_sep,
                    m_nucleus: mu_z * M_U_CGS,
                    sp: &z_state,
                };
                nc += 1;
            }
        }
        let (m, particles) = mix(&comps[..nc]);
        let st = finish(&m, particles, ln_p, ln_t, w.v * share);
        validate(&st).map_err(|what| {
            self.out_of_domain(log_p, log_t, y_he, format!("non-physical result: {what}"))
        })?;
        Ok(st)
    }
}

/// Mass fractions must be finite, non-negative and sum to 1 (to 1e-6).
fn check_composition(c: &Composition) -> Result<(), EosError> {
    let bad = |reason: String| EosError::Composition {
        eos: ID,
        x: c.x,
        y: c.y,
        z: c.z,
        reason,
    };
    for v in [c.x, c.y, c.z] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(bad("mass fractions must be finite and non-negative".into()));
        }
    }
    let sum = c.x + c.y + c.z;
    if (sum - 1.0).abs() > 1e-6 {
        return Err(bad(format!("X + Y + Z = {sum} ≠ 1")));
    }
    Ok(())
}

/// Response functions from the mixture's derivatives (module docs give the relations).
fn finish(m: &Sp, particles_per_gram: f64, ln_p: f64, ln_t: f64, frac_table: f64) -> EosState {
    let chi_rho = 1.0 / m.ln_rho_p_r;
    let chi_t = -m.ln_rho_t_r * chi_rho;
    let (sp, st) = (m.s_p_r, m.s_t_r);
    let inv_st = 1.0 / st.val;
    let grad = -sp.val * inv_st;
    let inv_st2 = inv_st * inv_st;
    let grad_ad = dpt(
        grad,
        -(sp.d_ln_p * st.val - sp.val * st.d_ln_p) * inv_st2,
        -(sp.d_ln_t * st.val - sp.val * st.d_ln_t) * inv_st2,
    );
    let cp = st.val;
    let p_over_rho_t = (ln_p - m.ln_rho.val - ln_t).exp();
    let cv = cp - p_over_rho_t * chi_t * chi_t * m.ln_rho_p_r;
    let gamma1 = chi_rho / (1.0 - chi_t * grad);
    EosState {
        ln_p,
        ln_t,
        ln_rho: m.ln_rho,
        s: m.s,
        u: m.u,
        grad_ad,
        chi_rho,
        chi_t,
        cp,
        cv,
        gamma1,
        mu: 1.0 / (particles_per_gram * M_U_CGS),
        frac_table,
    }
}

/// What makes a mixed state non-physical (the first failed check of [`validate`]).
#[derive(Debug, thiserror::Error)]
pub(crate) enum Unphysical {
    /// A value or partial derivative is NaN or infinite.
    #[error("a non-finite value")]
    NonFinite,
    /// Not c_p > c_v > 0.
    #[error("c_p = {cp:e}, c_v = {cv:e}")]
    HeatCapacities {
        /// c_p [erg g⁻¹ K⁻¹].
        cp: f64,
        /// c_v [erg g⁻¹ K⁻¹].
        cv: f64,
    },
    /// Not 0 < ∇_ad < 1.
    #[error("grad_ad = {0}")]
    GradAd(f64),
    /// Not χ_ρ > 0.
    #[error("chi_rho = {0}")]
    ChiRho(f64),
}

/// Finite values; c_p > c_v > 0; 0 < ∇_ad < 1; χ_ρ > 0.
pub(crate) fn validate(s: &EosState) -> Result<(), Unphysical> {
    let all = [
        s.ln_rho.val,
        s.ln_rho.d_ln_p,
        s.ln_rho.d_ln_t,
        s.s.val,
        s.s.d_ln_p,
        s.s.d_ln_t,
        s.u.val,
        s.u.d_ln_p,
        s.u.d_ln_t,
        s.grad_ad.val,
        s.grad_ad.d_ln_p,
        s.grad_ad.d_ln_t,
        s.chi_rho,
        s.chi_t,
        s.cp,
        s.cv,
        s.gamma1,
        s.mu,
    ];
    if all.iter().any(|v| !v.is_finite()) {
        return Err(Unphysical::NonFinite);
    }
    if !(s.cp > s.cv && s.cv > 0.0) {
        return Err(Unphysical::HeatCapacities { cp: s.cp, cv: s.cv });
    }
    if !(s.grad_ad.val > 0.0 && s.grad_ad.val < 1.0) {
        return Err(Unphysical::GradAd(s.grad_ad.val));
    }
    if s.chi_rho <= 0.0 {
        return Err(Unphysical::ChiRho(s.chi_rho));
    }
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The embedded copies of the SCvH95 files are the published ones (`data/scvh95/`'s
    /// `SHA256SUMS`, from the files' provenance); `Tables::load` relies on this test.
    #[test]
    fn embedded_tables_match_their_sha256sums() {
        assert!(verify_checksums(SHA256SUMS, &FILES).is_ok());
        assert!(FILES.len() >= 5);
    }

    /// The joint interpolant read at start-up is, byte for byte, the one the text tables
    /// give: node values, slopes, cross-derivatives and coverage.
    #[test]
    fn embedded_joint_grid_is_the_one_built_from_the_text_tables() {
        let built = joint_grid_bytes().unwrap();
        assert!(
            built == JOINT_GRID,
            "data/scvh95/{JOINT_GRID_NAME} is stale ({} bytes, built {}): regenerate it with \
             `cargo run --release -p kelvin-eos --example write_scvh_joint_grid`",
            JOINT_GRID.len(),
            built.len()
        );
        // Read back in place, it evaluates as the grid built from the text, also across
        // tile seams (tiles of 8 × 8 cells: every 0.08 × 8 dex in log T).
        let embedded = JointTable::embedded().unwrap();
        let from_text = JointTable::build(
            &parse_table(H_I_NAME, FILES[0].1).unwrap(),
            &parse_table(HE_NAME, FILES[1].1).unwrap(),
        )
        .unwrap();
        let (mut p, mut q) = (Sample::default(), Sample::default());
        let mut covered = 0;
        for i in 0..=300 {
            for j in 0..=200 {
                let (lt, lp) = (
                    2.1 + 4.9 * f64::from(i) / 300.0,
                    4.0 + 14.0 * f64::from(j) / 200.0,
                );
                let a = embedded.grid.eval(lt, lp, &mut p);
                assert_eq!(a, from_text.grid.eval(lt, lp, &mut q), "at {lt} {lp}");
                if a.is_some_and(|m| m == 3) {
                    covered += 1;
                    assert_eq!(format!("{p:?}"), format!("{q:?}"), "at {lt} {lp}");
                }
            }
        }
        assert!(covered > 30_000, "{covered}");
    }
}
