//! SCvH95 against CMS19 along a Jupiter-like adiabat.
//!
//! The adiabat is the CMS19 additive-volume mixture's (Y = 0.275, Z = 0) through T = 165 K at
//! P = 1 bar (Jupiter's 1-bar temperature, Seiff et al. 1998), integrated in ln P with
//! d ln T / d ln P = ∇_ad down to 40 Mbar. Along it ρ(P, T) of both EOS are compared.
//!
//! Literature: Chabrier et al. (2019) §6 (Figs. 12–13) and Miguel et al. (2016) find that
//! SCvH and the ab-initio-based EOS differ in density by a few per cent over most of the
//! Jupiter adiabat, up to ~5–10 % in the pressure-ionisation region near 1 Mbar. Asserted
//! bounds: |Δρ/ρ| < 15 % everywhere, median < 5 %.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::f64::consts::LN_10;

use kelvin_api::{Composition, Eos};
use kelvin_eos::cms19::{Cms19, Cms19Table};
use kelvin_eos::{PptTreatment, Scvh95, Scvh95Options};

const DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/eos/cms19"
);

/// One point of the adiabat: (log10 P [cgs], log10 T, ln ρ CMS19).
struct Point {
    log10_p: f64,
    log10_t: f64,
    ln_rho_cms: f64,
    grad_ad: f64,
}

fn integrate_adiabat(cms: &Cms19, comp: &Composition) -> (Vec<Point>, f64, f64) {
    let ln_p0 = 1e6f64.ln(); // 1 bar
    let ln_p1 = 4e13f64.ln(); // 40 Mbar
    let mut ln_t = 165f64.ln();
    let n = 4000;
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
    assert!(
        std::path::Path::new(DIR).is_dir(),
        "CMS19 test data missing: expected the tables in {DIR} (shared/data/eos/cms19)"
    );
    let cms = Cms19::from_dir(DIR, Cms19Table::Ivl).unwrap();
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    let (pts, s0, s1) = integrate_adiabat(&cms, &comp);

    println!("CMS19 adiabat (Y = 0.275), every 0.5 dex:");
    for p in pts.iter().step_by(pts.len() / 16) {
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
    // ∇_ad is the entropy's own derivative ratio: the integrated adiabat keeps s (RK4 error).
    assert!(
        (s1 / s0 - 1.0).abs() < 1e-3,
        "entropy drift {}",
        s1 / s0 - 1.0
    );
    assert!(pts.iter().all(|p| p.grad_ad > 0.0 && p.grad_ad < 1.0));

    // SCvH "interpolated" hydrogen EOS across the PPT (the version used in the comparisons
    // of Chabrier et al. 2019 and Miguel et al. 2016).
    let smooth = Scvh95::with_options(Scvh95Options {
        ppt: PptTreatment::Smoothed,
        ..Scvh95Options::default()
    })
    .unwrap();
    let (median, max) = compare("SCvH95 (H_TAB_I, smoothed PPT)", &smooth, &comp, &pts);
    // For information: the default, with the plasma-phase-transition tables.
    let ppt = Scvh95::with_options(Scvh95Options {
        ppt: PptTreatment::PhaseTables,
        ..Scvh95Options::default()
    })
    .unwrap();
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
