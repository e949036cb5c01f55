//! The ideal-gas extension below the tables: species from [`crate::ideal`] in the common
//! representation, and their C² blend with the table.

use super::mixture::{dpt, Sp};
use super::{
    LOG10_P_BLEND_WIDTH, LOG10_P_TABLE_MIN, LOG10_P_T_BLEND_END, LOG10_P_T_BLEND_TAPER,
    LOG10_T_BLEND_WIDTH, LOG10_T_TABLE_MIN,
};
use crate::dual::D2;
use crate::ideal::IdealSpecies;
use kelvin_api::Dpt;
use std::f64::consts::LN_10;

impl Sp {
    /// From an ideal species (exact derivatives), with an entropy offset.
    pub(super) fn from_ideal(q: &IdealSpecies, s_offset: f64) -> Self {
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
    pub(super) fn blend(tab: &Sp, ide: &Sp, w: &D2) -> Sp {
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

/// The quintic smoothstep 6u⁵ − 15u⁴ + 10u³ of u = (x − lo)/width (0 below, 1 above; C²),
/// as (value, d/dx, d²/dx²).
pub(super) fn smootherstep(x: f64, lo: f64, width: f64) -> (f64, f64, f64) {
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
pub(super) fn table_weight(log_p: f64, log_t: f64) -> D2 {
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
