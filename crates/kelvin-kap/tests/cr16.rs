//! The MESA r7623 combination against the published tables: pure Freedman below the blend,
//! pure OPAL (interpolated in X) above, MESA's κ-linear blend in between, the Z scaling by the
//! Freedman (2014) coefficient, and the high-R continuation.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use approx::{assert_abs_diff_eq, assert_relative_eq};
use common::{data_file, ln_rho_of, ln_t_of, plain_mesa, plain_opal};
use kelvin_api::{Composition, Opacity};
use kelvin_kap::{BlendShape, Cr16Opacity, Cr16Options, FreedmanZScaling};
use std::f64::consts::{LN_10, PI};

fn log_kappa(k: &Cr16Opacity, comp: &Composition, r: f64, t: f64) -> (f64, f64) {
    let s = k.kappa(comp, ln_rho_of(r, t), ln_t_of(t)).unwrap();
    (s.ln_kappa / LN_10, s.frac_lowt)
}

#[test]
fn below_the_blend_it_is_the_freedman_table_scaled_by_the_2014_met_term() {
    let (log_t, log_r, vals) = plain_mesa(&data_file("lowT_Freedman11_z0.02.data"));
    let k = Cr16Opacity::new(Cr16Options::default()).unwrap();
    let z002 = Composition {
        x: 0.72,
        y: 0.26,
        z: 0.02,
    };
    let cr16 = Composition::cr16();
    // [M/H] = log10(0.03 / 0.02) with MESA r7623 labels; shift c13 [M/H] (1/2 + atan(..)/pi).
    let met = (0.03f64 / 0.02).log10();
    for (i, &t) in log_t.iter().enumerate().filter(|(_, &t)| t <= 3.80) {
        for (j, &r) in log_r.iter().enumerate().filter(|(_, &r)| r <= 8.5) {
            let (f, frac) = log_kappa(&k, &z002, r, t);
            assert_abs_diff_eq!(f, vals[i][j], epsilon = 1e-10);
            assert_eq!(frac, 1.0);
            let shift = 0.8321 * met * (0.5 + ((t - 2.5) / 0.2).atan() / PI);
            assert_abs_diff_eq!(
                log_kappa(&k, &cr16, r, t).0,
                vals[i][j] + shift,
                epsilon = 1e-10
            );
        }
    }
    // Unscaled option: the table itself at Z = 0.03.
    let u = Cr16Opacity::new(Cr16Options {
        z_scaling: FreedmanZScaling::Unscaled,
        ..Cr16Options::default()
    })
    .unwrap();
    let i = log_t.iter().position(|&t| t == 3.3).unwrap();
    let j = log_r.iter().position(|&r| (r - 4.0).abs() < 1e-9).unwrap();
    assert_abs_diff_eq!(
        log_kappa(&u, &cr16, 4.0, 3.3).0,
        vals[i][j],
        epsilon = 1e-10
    );
}

#[test]
fn above_the_blend_it_is_opal_linear_in_x_at_the_published_nodes() {
    let (log_t, log_r, a) = plain_opal(&data_file("opal_gs98_X0.70_Z0.03.txt"));
    let (_, _, b) = plain_opal(&data_file("opal_gs98_X0.80_Z0.03.txt"));
    let k = Cr16Opacity::new(Cr16Options::default()).unwrap();
    let comp = Composition::cr16();
    let mut n = 0;
    for (i, &t) in log_t
        .iter()
        .enumerate()
        .filter(|(_, &t)| (3.9..=6.0).contains(&t))
    {
        for (j, &r) in log_r.iter().enumerate().filter(|(_, &r)| r <= 0.5) {
            let (f, frac) = log_kappa(&k, &comp, r, t);
            assert_abs_diff_eq!(f, 0.8 * a[i][j] + 0.2 * b[i][j], epsilon = 1e-10);
            assert_eq!(frac, 0.0);
            n += 1;
        }
        // Beyond OPAL's edge: kappa proportional to rho from the log R = 1 node.
        let edge = 0.8 * a[i][18] + 0.2 * b[i][18];
        assert_eq!(log_r[18], 1.0);
        for r in [1.0, 2.5, 6.0] {
            assert_abs_diff_eq!(
                log_kappa(&k, &comp, r, t).0,
                edge + (r - 1.0),
                epsilon = 1e-10
            );
        }
    }
    assert!(n > 250);
}

#[test]
fn in_the_blend_kappa_is_linear_in_kappa_with_mesa_weights_at_the_midpoint_and_ends() {
    // At log T = 3.84 both the smoothstep and MESA's linear alpha are 1/2; check
    // kappa = (kappa_lowT + kappa_OPAL)/2 against the two tables' own values there.
    let lowt_only = Cr16Opacity::new(Cr16Options {
        blend_log10_t_lower: 4.4,
        blend_log10_t_upper: 4.5,
        ..Cr16Options::default()
    })
    .unwrap();
    let opal_only = Cr16Opacity::new(Cr16Options {
        blend_log10_t_lower: 3.75,
        blend_log10_t_upper: 3.76,
        ..Cr16Options::default()
    })
    .unwrap();
    let comp = Composition::cr16();
    for shape in [BlendShape::Smoothstep, BlendShape::Linear] {
        let k = Cr16Opacity::new(Cr16Options {
            blend_shape: shape,
            ..Cr16Options::default()
        })
        .unwrap();
        for r in [-6.0, -2.0, 0.0, 0.8, 3.0] {
            let (f, frac) = log_kappa(&k, &comp, r, 3.84);
            let kl = 10f64.powf(log_kappa(&lowt_only, &comp, r, 3.84).0);
            let ko = 10f64.powf(log_kappa(&opal_only, &comp, r, 3.84).0);
            assert_relative_eq!(10f64.powf(f), 0.5 * (kl + ko), max_relative = 1e-12);
            assert_abs_diff_eq!(frac, 0.5, epsilon = 1e-12);
        }
        // A quarter of the way in: MESA alpha = 0.25, smoothstep 0.15625.
        let alpha = match shape {
            BlendShape::Linear => 0.25,
            BlendShape::Smoothstep => 0.15625,
        };
        let (f, frac) = log_kappa(&k, &comp, -2.0, 3.82);
        let kl = 10f64.powf(log_kappa(&lowt_only, &comp, -2.0, 3.82).0);
        let ko = 10f64.powf(log_kappa(&opal_only, &comp, -2.0, 3.82).0);
        assert_relative_eq!(
            10f64.powf(f),
            (1.0 - alpha) * kl + alpha * ko,
            max_relative = 1e-9
        );
        assert_abs_diff_eq!(frac, 1.0 - alpha, epsilon = 1e-9);
    }
}

#[test]
fn cache_and_per_call_opal_paths_agree() {
    let cached = Cr16Opacity::new(Cr16Options::default()).unwrap();
    let plain = Cr16Opacity::new(Cr16Options {
        cache_composition: None,
        ..Cr16Options::default()
    })
    .unwrap();
    let comp = Composition::cr16();
    for t in [3.82, 3.9, 4.13, 4.77, 5.5, 6.9] {
        for r in [-7.3, -4.1, -0.3, 0.66, 1.7, 5.0] {
            let a = cached.kappa(&comp, ln_rho_of(r, t), ln_t_of(t)).unwrap();
            let b = plain.kappa(&comp, ln_rho_of(r, t), ln_t_of(t)).unwrap();
            assert_relative_eq!(
                a.ln_kappa,
                b.ln_kappa,
                max_relative = 1e-12,
                epsilon = 1e-12
            );
            assert_relative_eq!(a.d_ln_kappa_d_ln_t, b.d_ln_kappa_d_ln_t, epsilon = 1e-9);
            assert_relative_eq!(a.d_ln_kappa_d_ln_rho, b.d_ln_kappa_d_ln_rho, epsilon = 1e-9);
        }
    }
}
