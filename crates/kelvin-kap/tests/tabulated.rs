//! `Tabulated`: the re-tabulated MESA r7623 combination against the direct evaluation.
//!
//! The tolerance is set by the tables themselves: Freedman et al. and OPAL print log10 κ to
//! three decimals (±5e-4 dex of rounding), so a re-tabulation error below half of that,
//! 2.5e-4 dex, changes nothing the tables resolve. Over the envelope domain, on points of a
//! fine quasi-random sequence (log T 1.9–6.9, log R −7.9 … 11.9: both tables, the blend, the
//! two log R continuations), the largest |Δ log10 κ| must stay below it. The partials enter
//! only the Newton Jacobian (how fast it converges, not where to): within 10 % of
//! max(1, |partial|) there (the direct partials are only C⁰ across the tables' cells).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use kelvin_api::{Composition, Opacity};
use kelvin_kap::{Cr16Opacity, Cr16Options, Tabulated};
use std::f64::consts::LN_10;
use std::sync::Arc;

fn comp() -> Composition {
    Composition {
        x: 0.72,
        y: 0.25,
        z: 0.03,
    }
}

/// The i-th point of the 2-D Halton sequence (bases 2, 3) in [0, 1)².
fn halton(mut i: usize) -> (f64, f64) {
    let radical = |mut k: usize, b: usize| {
        let (mut f, mut r) = (1.0, 0.0);
        while k > 0 {
            f /= b as f64;
            r += f * (k % b) as f64;
            k /= b;
        }
        r
    };
    i += 1;
    (radical(i, 2), radical(i, 3))
}

#[test]
fn re_tabulated_opacity_agrees_with_the_direct_combination() {
    let direct = Arc::new(
        Cr16Opacity::new(Cr16Options {
            cache_composition: Some(comp()),
            ..Cr16Options::default()
        })
        .unwrap(),
    );
    let tab = Tabulated::new(direct.clone(), comp());
    let (mut worst_f, mut worst_d, mut scale_d) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut where_f = (0.0, 0.0);
    let mut both = 0;
    for k in 0..40_000 {
        let (a, b) = halton(k);
        let log10_t = 1.9 + 5.0 * a;
        let log10_r = -7.9 + 19.8 * b;
        let ln_t = log10_t * LN_10;
        let ln_rho = (log10_r + 3.0 * log10_t - 18.0) * LN_10;
        let (d, t) = (
            direct.kappa(&comp(), ln_rho, ln_t),
            tab.kappa(&comp(), ln_rho, ln_t),
        );
        assert_eq!(
            d.is_ok(),
            t.is_ok(),
            "domain differs at log T {log10_t}, log R {log10_r}"
        );
        let (Ok(d), Ok(t)) = (d, t) else { continue };
        both += 1;
        // The structure equations' call: the same κ and partials, without frac_lowt.
        let w = tab.kappa_without_fraction(&comp(), ln_rho, ln_t).unwrap();
        assert_eq!(
            (w.ln_kappa, w.d_ln_kappa_d_ln_rho, w.d_ln_kappa_d_ln_t),
            (t.ln_kappa, t.d_ln_kappa_d_ln_rho, t.d_ln_kappa_d_ln_t)
        );
        let df = (d.ln_kappa - t.ln_kappa).abs() / LN_10;
        if df > worst_f {
            worst_f = df;
            where_f = (log10_t, log10_r);
        }
        let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(1.0);
        worst_d = worst_d
            .max(rel(d.d_ln_kappa_d_ln_rho, t.d_ln_kappa_d_ln_rho))
            .max(rel(d.d_ln_kappa_d_ln_t, t.d_ln_kappa_d_ln_t));
        scale_d = scale_d
            .max(d.d_ln_kappa_d_ln_rho.abs())
            .max(d.d_ln_kappa_d_ln_t.abs());
        assert!((0.0..=1.0).contains(&t.frac_lowt));
        assert!(
            (d.frac_lowt - t.frac_lowt).abs() < 0.05,
            "frac_lowt at {log10_t} {log10_r}"
        );
    }
    eprintln!(
        "{both} points: max |d log10 kappa| {worst_f:.2e} dex at (log T, log R) = {where_f:?}; \
         max partial error {worst_d:.3e} of max(1, |partial|) (largest partial {scale_d:.0}); {} tiles, cells \
         (served, deferred) {:?}",
        tab.tiles_built(),
        tab.cells_built()
    );
    assert!(both > 30_000);
    assert!(
        worst_f < 2.5e-4,
        "max |d log10 kappa| = {worst_f:e} at {where_f:?}"
    );
    assert!(
        worst_d < 0.1,
        "partials: {worst_d} relative to max(1, |partial|)"
    );
}

#[test]
fn other_compositions_and_bad_input_go_to_the_direct_combination() {
    let direct = Arc::new(Cr16Opacity::new(Cr16Options::default()).unwrap());
    let tab = Tabulated::new(direct.clone(), comp());
    let other = Composition {
        x: 0.70,
        y: 0.28,
        z: 0.02,
    };
    let (ln_rho, ln_t) = ((-6.0f64) * LN_10, 3.0 * LN_10);
    assert_eq!(
        tab.kappa(&other, ln_rho, ln_t).unwrap(),
        direct.kappa(&other, ln_rho, ln_t).unwrap()
    );
    assert_eq!(tab.tiles_built(), 0, "another composition builds no tile");
    for (r, t) in [(f64::NAN, ln_t), (ln_rho, f64::INFINITY), (ln_rho, 1.0)] {
        let (a, b) = (tab.kappa(&comp(), r, t), direct.kappa(&comp(), r, t));
        assert!(a.is_err());
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
    }
    assert_eq!(tab.id(), direct.id());
}
