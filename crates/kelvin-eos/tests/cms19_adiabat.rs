//! SCvH95 against CMS19 along a Jupiter-like adiabat.
//!
//! The adiabat is the CMS19 additive-volume mixture's (Y = 0.275, Z = 0) isentrope through
//! T = 165 K at P = 1 bar (Jupiter's 1-bar temperature, Seiff et al. 1998), integrated in ln P
//! with d ln T / d ln P = ∇_ad. Along it ρ(P, T) of both EOS are compared.
//!
//! Literature: Chabrier et al. (2019) §6 (Figs. 12–13) and Miguel et al. (2016) find that
//! SCvH and the ab-initio-based EOS differ in density by a few per cent over most of the
//! Jupiter adiabat, up to ~5–10 % in the pressure-ionisation region near 1 Mbar. Asserted
//! bounds: |Δρ/ρ| < 15 % everywhere, median < 5 % over the whole adiabat.
//!
//! Always (the slices of the published tables in `tests/data/cms19_slice/`): two pieces of
//! the adiabat. 1–10 bar in the cool slice, integrated from (1 bar, 165 K), where both EOS are
//! the nearly ideal H₂/He gas (|Δρ/ρ| < 1 %); and 0.1–10 Mbar in the dense slice, started at
//! the temperature where the tabulated entropy at 0.1 Mbar equals the 1-bar value (the
//! adiabat is the isentrope), where the two EOS differ most (< 15 %, and by more than 2 %).
//! With the full published tables (`KELVIN_DATA`): the whole adiabat from 1 bar to 40 Mbar.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod cms19_support;

use std::f64::consts::LN_10;

use cms19_support::{load_full, load_slice, note_no_full_tables, Slice};
use kelvin_api::{Composition, Eos};
use kelvin_eos::cms19::{Cms19, Cms19Table};
use kelvin_eos::{PptTreatment, Scvh95, Scvh95Options};

/// One point of the adiabat: (log10 P [cgs], log10 T, ln ρ CMS19).
struct Point {
    log10_p: f64,
    log10_t: f64,
    ln_rho_cms: f64,
    grad_ad: f64,
}

/// Integrates the adiabat from (ln P0, ln T0) to ln P1 in `n` RK4 steps in ln P; returns the
/// points and the entropy at both ends.
fn integrate_adiabat(
    cms: &Cms19,
    comp: &Composition,
    (ln_p0, ln_t0): (f64, f64),
    ln_p1: f64,
    n: usize,
) -> (Vec<Point>, f64, f64) {
    let mut ln_t = ln_t0;
    let h = (ln_p1 - ln_p0) / n as f64;
    let grad = |ln_p: f64, ln_t: f64| {
        cms.eval_pt(comp, ln_p, ln_t)
            .unwrap_or_else(|e| panic!("adiabat left the CMS19 table: {e}"))
            .grad_ad
            .val
    };
    let s0 = cms.eval_pt(comp, ln_p0, ln_t).unwrap().s.val;
    let mut pts = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let ln_p = ln_p0 + h * k as f64;
        let st = cms.eval_pt(comp, ln_p, ln_t).unwrap();
        pts.push(Point {
            log10_p: ln_p / LN_10,
            log10_t: ln_t / LN_10,
            ln_rho_cms: st.ln_rho.val,
            grad_ad: st.grad_ad.val,
        });
        if k == n {
            break;
        }
        // Classical RK4 in ln P.
        let k1 = grad(ln_p, ln_t);
        let k2 = grad(ln_p + 0.5 * h, ln_t + 0.5 * h * k1);
        let k3 = grad(ln_p + 0.5 * h, ln_t + 0.5 * h * k2);
        let k4 = grad(ln_p + h, ln_t + h * k3);
        ln_t += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    let s1 = cms.eval_pt(comp, ln_p1, ln_t).unwrap().s.val;
    (pts, s0, s1)
}

/// The temperature (ln T) at which the entropy at ln P equals `s`, by bisection between
/// `ln_t_lo` and `ln_t_hi` (s rises with T: c_p > 0).
fn ln_t_of_entropy(cms: &Cms19, comp: &Composition, ln_p: f64, s: f64, lo: f64, hi: f64) -> f64 {
    let f = |ln_t: f64| cms.eval_pt(comp, ln_p, ln_t).unwrap().s.val - s;
    let (mut a, mut b) = (lo, hi);
    assert!(
        f(a) < 0.0 && f(b) > 0.0,
        "the entropy {s:e} is not bracketed at log10 P = {}",
        ln_p / LN_10
    );
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if f(m) < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Prints the adiabat every `pts.len() / 16` points and checks that it keeps its entropy
/// (∇_ad is the entropy's own derivative ratio: the drift is the RK4 error) and that
/// 0 < ∇_ad < 1 along it.
fn check_adiabat(label: &str, pts: &[Point], s0: f64, s1: f64) {
    println!("{label} (Y = 0.275):");
    for p in pts.iter().step_by((pts.len() / 16).max(1)) {
        println!(
            "  log10 P = {:6.2}  log10 T = {:6.3}  rho = {:10.4e}  grad_ad = {:.3}",
            p.log10_p,
            p.log10_t,
            p.ln_rho_cms.exp(),
            p.grad_ad
        );
    }
    let last = pts.last().unwrap();
    println!(
        "end: log10 P = {:.3}, T = {:.0} K; entropy drift (s_end - s_0)/s_0 = {:.2e}",
        last.log10_p,
        10f64.powf(last.log10_t),
        s1 / s0 - 1.0
    );
    assert!(
        (s1 / s0 - 1.0).abs() < 1e-3,
        "{label}: entropy drift {}",
        s1 / s0 - 1.0
    );
    assert!(pts.iter().all(|p| p.grad_ad > 0.0 && p.grad_ad < 1.0));
}

/// SCvH "interpolated" hydrogen EOS across the PPT (the version used in the comparisons of
/// Chabrier et al. 2019 and Miguel et al. 2016), and the default with the PPT phase tables.
fn scvh_pair() -> (Scvh95, Scvh95) {
    let smooth = Scvh95::with_options(Scvh95Options {
        ppt: PptTreatment::Smoothed,
        ..Scvh95Options::default()
    })
    .unwrap();
    let ppt = Scvh95::with_options(Scvh95Options {
        ppt: PptTreatment::PhaseTables,
        ..Scvh95Options::default()
    })
    .unwrap();
    (smooth, ppt)
}

/// 1 bar and Jupiter's temperature there, (ln P [dyn cm⁻²], ln T [K]).
fn one_bar_165_k() -> (f64, f64) {
    (1e6f64.ln(), 165f64.ln())
}

fn compare(label: &str, scvh: &Scvh95, comp: &Composition, pts: &[Point]) -> (f64, f64) {
    println!("\n{label}: |drho/rho| = |rho_SCvH / rho_CMS19 - 1| by pressure decade");
    println!(
        "{:>12} {:>6} {:>10} {:>10} {:>10} {:>10} {:>9}",
        "log10 P cgs", "n", "log10 T", "rho_CMS", "median", "max", "signed@max"
    );
    let mut all = Vec::new();
    let mut dec = 6;
    while dec < 14 {
        let sel: Vec<&Point> = pts
            .iter()
            .filter(|p| p.log10_p >= dec as f64 && p.log10_p < (dec + 1) as f64)
            .collect();
        dec += 1;
        if sel.is_empty() {
            continue;
        }
        let mut d: Vec<(f64, f64)> = sel
            .iter()
            .map(|p| {
                let st = scvh
                    .eval_pt(comp, p.log10_p * LN_10, p.log10_t * LN_10)
                    .unwrap_or_else(|e| panic!("SCvH95 failed on the adiabat: {e}"));
                let signed = (st.ln_rho.val - p.ln_rho_cms).exp() - 1.0;
                (signed.abs(), signed)
            })
            .collect();
        all.extend(d.iter().map(|x| x.0));
        let mid = sel[sel.len() / 2];
        d.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
        let (max, signed) = d[d.len() - 1];
        println!(
            "{:>5}-{:<6} {:>6} {:>10.3} {:>10.3e} {:>9.2}% {:>9.2}% {:>+8.2}%",
            dec - 1,
            dec,
            d.len(),
            mid.log10_t,
            mid.ln_rho_cms.exp(),
            100.0 * d[d.len() / 2].0,
            100.0 * max,
            100.0 * signed
        );
    }
    all.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let (median, max) = (all[all.len() / 2], all[all.len() - 1]);
    println!(
        "whole adiabat: median {:.2} %, max {:.2} % ({} points)",
        100.0 * median,
        100.0 * max,
        all.len()
    );
    (median, max)
}

#[test]
fn scvh95_and_cms19_densities_agree_along_a_jupiter_adiabat() {
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    let (smooth, ppt) = scvh_pair();

    // 1-10 bar, cool slice: the molecular, nearly ideal gas.
    let cool = load_slice(Slice::Cool, Cms19Table::Ivl);
    let (pts, s0, s1) = integrate_adiabat(&cool, &comp, one_bar_165_k(), 1e7f64.ln(), 500);
    check_adiabat("CMS19 adiabat, 1-10 bar (cool slice)", &pts, s0, s1);
    let (_, max_cool) = compare("SCvH95 (H_TAB_I, smoothed PPT)", &smooth, &comp, &pts);
    assert!(max_cool < 0.01, "1-10 bar: max |drho/rho| = {max_cool}");
    let s_1bar = s0;

    // 0.1-10 Mbar, dense slice: from the temperature of the same entropy at 0.1 Mbar.
    let dense = load_slice(Slice::Dense, Cms19Table::Ivl);
    let ln_p_start = 1e11f64.ln();
    let ln_t_start = ln_t_of_entropy(&dense, &comp, ln_p_start, s_1bar, 3.5 * LN_10, 4.1 * LN_10);
    println!(
        "\nentropy of (1 bar, 165 K): {s_1bar:.6e} erg/g/K; same entropy at 0.1 Mbar: T = {:.1} K",
        ln_t_start.exp()
    );
    // Up to 10 Mbar, the slice's last pressure, less 0.001 dex so that round-off in ln P
    // cannot step past it.
    let ln_p_end = 12.999 * LN_10;
    let (pts, s0, s1) = integrate_adiabat(&dense, &comp, (ln_p_start, ln_t_start), ln_p_end, 1000);
    check_adiabat("CMS19 adiabat, 0.1-10 Mbar (dense slice)", &pts, s0, s1);
    let (_, max) = compare("SCvH95 (H_TAB_I, smoothed PPT)", &smooth, &comp, &pts);
    let (_, max_ppt) = compare("SCvH95 (PPT phase tables)", &ppt, &comp, &pts);
    println!(
        "0.1-10 Mbar: smoothed max {:.2} %; PPT max {:.2} % (for information)",
        100.0 * max,
        100.0 * max_ppt
    );
    assert!(max < 0.15, "0.1-10 Mbar: max |drho/rho| = {max}");
    assert!(
        max > 0.02,
        "0.1-10 Mbar: max |drho/rho| = {max}: the two EOS should differ here"
    );

    // The whole adiabat, 1 bar - 40 Mbar, with the full tables.
    let Some(full) = load_full(Cms19Table::Ivl) else {
        note_no_full_tables("scvh95_and_cms19_densities_agree_along_a_jupiter_adiabat");
        return;
    };
    let (pts, s0, s1) = integrate_adiabat(&full, &comp, one_bar_165_k(), 4e13f64.ln(), 4000);
    check_adiabat("CMS19 adiabat, 1 bar - 40 Mbar (full tables)", &pts, s0, s1);
    // It passes 0.1 Mbar where the dense slice's isentrope starts (interpolation near the
    // slice's edge differs from the full table's only in the node slopes).
    let at = pts
        .iter()
        .min_by(|a, b| {
            (a.log10_p - 11.0)
                .abs()
                .partial_cmp(&(b.log10_p - 11.0).abs())
                .unwrap()
        })
        .unwrap();
    assert!((at.log10_p - 11.0).abs() < 0.01);
    assert!(
        (at.log10_t - ln_t_start / LN_10).abs() < 2e-3,
        "full adiabat at 0.1 Mbar: log10 T {} vs {} from the dense slice",
        at.log10_t,
        ln_t_start / LN_10
    );
    let (median, max) = compare("SCvH95 (H_TAB_I, smoothed PPT)", &smooth, &comp, &pts);
    let (median_ppt, max_ppt) = compare("SCvH95 (PPT phase tables)", &ppt, &comp, &pts);
    println!(
        "summary: smoothed median {:.2} % max {:.2} %; PPT median {:.2} % max {:.2} %",
        100.0 * median,
        100.0 * max,
        100.0 * median_ppt,
        100.0 * max_ppt
    );
    assert!(max < 0.15, "max |drho/rho| = {max}");
    assert!(median < 0.05, "median |drho/rho| = {median}");
}
