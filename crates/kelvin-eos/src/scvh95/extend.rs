//! Extensions of the SCvH tables built with the interpolants: ideal-gas isotherms below the
//! lowest tabulated one, and the cold dense fluid above log P 11.41 below log T 3.62.

use super::fields::*;
use super::LOG10_T_TABLE_MIN;
use crate::ideal;
use std::f64::consts::LN_10;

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
pub(super) fn extend_cold_dense(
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
pub(super) fn extend_low_t(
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
