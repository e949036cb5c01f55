//! Value and first derivatives are continuous across every blend boundary and table edge of
//! the combined opacity; MESA's linear blend weight is shown to break derivative continuity
//! (so the test can fail).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{ln_rho_of, ln_t_of};
use kelvin_api::{Composition, KapState, Opacity};
use kelvin_kap::{BlendShape, Cr16Opacity, Cr16Options};

/// Half-widths of the step across a boundary [dex]. A C¹ function's value and derivative
/// differences across the boundary shrink in proportion to the step (the second derivative
/// can be large: where the OPAL and Freedman values differ by 10³·⁵ the blend has
/// |f''| ~ 10⁶ per dex²), whereas a jump does not shrink. So the test compares the two steps:
/// going from `D1` to `D2` = `D1`/100 must reduce every difference ≳ 50-fold (or to rounding).
const D1: f64 = 1e-7;
const D2: f64 = 1e-9;

fn at(k: &Cr16Opacity, log_r: f64, log_t: f64) -> KapState {
    k.kappa(
        &Composition::cr16(),
        ln_rho_of(log_r, log_t),
        ln_t_of(log_t),
    )
    .unwrap()
}

/// (|Δ ln κ|, max |Δ derivative|) between two states.
fn jumps(a: KapState, b: KapState) -> (f64, f64) {
    let dv = (a.ln_kappa - b.ln_kappa).abs();
    let dd = (a.d_ln_kappa_d_ln_rho - b.d_ln_kappa_d_ln_rho)
        .abs()
        .max((a.d_ln_kappa_d_ln_t - b.d_ln_kappa_d_ln_t).abs());
    (dv, dd)
}

/// Differences across the boundary at (r, t) along (dr, dt), for half-width `d`.
fn across(k: &Cr16Opacity, r: f64, t: f64, dr: f64, dt: f64, d: f64) -> (f64, f64) {
    jumps(at(k, r - dr * d, t - dt * d), at(k, r + dr * d, t + dt * d))
}

/// True when both the value and the derivatives are continuous at the boundary.
fn is_c1(k: &Cr16Opacity, r: f64, t: f64, dr: f64, dt: f64) -> Result<(), String> {
    let (v1, d1) = across(k, r, t, dr, dt, D1);
    let (v2, d2) = across(k, r, t, dr, dt, D2);
    let s = at(k, r, t);
    let scale = 1.0 + s.d_ln_kappa_d_ln_rho.abs().max(s.d_ln_kappa_d_ln_t.abs());
    // Rounding floor: ln kappa to ~1e-15 relative, derivatives to ~1e-12.
    let ok_v = v2 <= v1 / 50.0 + 1e-13 * (1.0 + s.ln_kappa.abs());
    let ok_d = d2 <= d1 / 50.0 + 1e-9 * scale;
    if ok_v && ok_d {
        Ok(())
    } else {
        Err(format!(
            "value diff {v1:e} -> {v2:e}, derivative diff {d1:e} -> {d2:e}"
        ))
    }
}

fn assert_c1(k: &Cr16Opacity, r: f64, t: f64, dr: f64, dt: f64, what: &str) {
    if let Err(e) = is_c1(k, r, t, dr, dt) {
        panic!("{what}: not C1: {e}");
    }
}

fn default() -> Cr16Opacity {
    Cr16Opacity::new(Cr16Options::default()).unwrap()
}

#[test]
fn continuous_across_the_log_t_blend_boundaries() {
    let k = default();
    for t in [3.80, 3.88] {
        for r in [-7.5, -6.0, -3.0, 0.0, 0.7, 2.0, 5.0, 8.7, 10.0] {
            assert_c1(&k, r, t, 0.0, 1.0, &format!("log T = {t}, log R = {r}"));
        }
    }
    let old = Cr16Opacity::new(Cr16Options {
        blend_log10_t_lower: 4.0,
        blend_log10_t_upper: 4.1,
        ..Cr16Options::default()
    })
    .unwrap();
    for t in [4.0, 4.1] {
        for r in [-6.0, 0.0, 3.0] {
            assert_c1(
                &old,
                r,
                t,
                0.0,
                1.0,
                &format!("old blend, log T = {t}, log R = {r}"),
            );
        }
    }
}

#[test]
fn continuous_across_the_opal_high_r_edge_and_its_continuation() {
    let k = default();
    for r in [0.5, 1.0] {
        for t in [3.81, 3.84, 3.87, 3.9, 4.0, 4.3, 4.5, 5.0, 6.5] {
            assert_c1(&k, r, t, 1.0, 0.0, &format!("log R = {r}, log T = {t}"));
        }
    }
}

#[test]
fn continuous_across_the_freedman_high_r_edge_and_its_continuation() {
    let k = default();
    for r in [8.5, 9.0] {
        for t in [1.9, 2.2, 2.7, 3.0, 3.5, 3.79, 3.84] {
            assert_c1(&k, r, t, 1.0, 0.0, &format!("log R = {r}, log T = {t}"));
        }
    }
}

#[test]
fn continuous_across_interior_table_nodes() {
    let k = default();
    // Freedman node lines log T = 3.30, log R = 4.0; OPAL node lines log T = 4.00, log R = -3.0.
    for (r, t) in [(4.0, 3.3), (-2.0, 3.3), (4.0, 2.5)] {
        assert_c1(&k, r, t, 0.0, 1.0, "Freedman log T node");
        assert_c1(&k, r, t, 1.0, 0.0, "Freedman log R node");
    }
    for (r, t) in [(-3.0, 4.0), (-6.0, 5.0), (0.0, 4.5)] {
        assert_c1(&k, r, t, 0.0, 1.0, "OPAL log T node");
        assert_c1(&k, r, t, 1.0, 0.0, "OPAL log R node");
    }
}

#[test]
fn scans_through_the_whole_domain_show_no_jumps() {
    // Along lines crossing every boundary: |f(x + h) - f(x)| must be bounded by h times the
    // larger of the end slopes (plus curvature slack), which a step of 1e-6 in ln kappa violates.
    let k = default();
    let h = 1e-5;
    let lines: [(f64, f64, f64, f64); 4] = [
        (-4.0, 3.6, 0.0, 1.0),  // log T from 3.6 to 4.6 at log R = -4
        (1.5, 3.6, 0.0, 1.0),   // log R = 1.5 (OPAL continuation) across the blend
        (-1.0, 3.84, 1.0, 0.0), // log R from -1 to 11 at log T = 3.84 (in the blend)
        (6.0, 2.5, 1.0, 0.0),   // log R from 6 to 11 at log T = 2.5
    ];
    for (r0, t0, dr, dt) in lines {
        let n = 100_000;
        let mut prev = at(&k, r0, t0);
        for i in 1..=n {
            let s = i as f64 * h;
            let (r, t) = (r0 + dr * s, t0 + dt * s);
            let cur = at(&k, r, t);
            // Directional slope of ln kappa per dex along the line.
            let slope = |q: &KapState| {
                (dr * q.d_ln_kappa_d_ln_rho
                    + dt * (q.d_ln_kappa_d_ln_t + 3.0 * q.d_ln_kappa_d_ln_rho))
                    * std::f64::consts::LN_10
            };
            let bound = h * slope(&prev).abs().max(slope(&cur).abs()) + 1e3 * h * h + 1e-12;
            let dv = (cur.ln_kappa - prev.ln_kappa).abs();
            assert!(
                dv <= bound,
                "jump {dv} > {bound} at log R = {r}, log T = {t}"
            );
            prev = cur;
        }
    }
}

#[test]
fn mesa_linear_blend_weight_has_a_derivative_jump() {
    // Negative control: with MESA's linear alpha the value is continuous at log T = 3.80 but
    // the T-derivative jumps (OPAL and Freedman differ by a factor ~10 at log R = 0), so the
    // C1 check above must reject it.
    let k = Cr16Opacity::new(Cr16Options {
        blend_shape: BlendShape::Linear,
        ..Cr16Options::default()
    })
    .unwrap();
    let (v1, d1) = across(&k, 0.0, 3.80, 0.0, 1.0, D1);
    let (v2, d2) = across(&k, 0.0, 3.80, 0.0, 1.0, D2);
    assert!(v2 < v1 / 50.0, "value not continuous: {v1} -> {v2}");
    assert!(d2 > 1.0 && d2 > 0.9 * d1, "derivative jump {d1} -> {d2}");
    assert!(is_c1(&k, 0.0, 3.80, 0.0, 1.0).is_err());
}
