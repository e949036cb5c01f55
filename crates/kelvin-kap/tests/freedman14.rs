//! The Freedman et al. (2014) fit against the values in `tests/data/freedman2014_fit.md` and its
//! coefficient CSV (copies of the shared data set's files, see `tests/data/README.md`); the
//! ideal-gas pressure against the Freedman (2008) table's (P, ρ).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use approx::{assert_abs_diff_eq, assert_relative_eq};
use common::data_file;
use kelvin_api::constants::{K_BOLTZMANN_CGS, M_U_CGS};
use kelvin_api::{Composition, KapError, Opacity};
use kelvin_kap::freedman14::{met_term_high_p, molecular_mu, COEFFS_T_GE_800K, COEFFS_T_LT_800K};
use kelvin_kap::{parse_freedman08_raw, Freedman14, Freedman14Domain};

#[test]
fn coefficients_match_the_csv_digit_for_digit() {
    let csv = data_file("freedman2014_fit_coefficients.csv");
    let mut n = 0;
    for l in csv.lines().filter(|l| l.starts_with('c')) {
        let f: Vec<&str> = l.split(',').collect();
        let k: usize = f[0][1..].parse().unwrap();
        let (cold, warm): (f64, f64) = (f[1].parse().unwrap(), f[2].parse().unwrap());
        assert_eq!(COEFFS_T_LT_800K[k - 1], cold, "c{k} (T < 800 K)");
        assert_eq!(COEFFS_T_GE_800K[k - 1], warm, "c{k} (T >= 800 K)");
        n += 1;
    }
    assert_eq!(n, 13);
}

#[test]
fn fit_reproduces_the_spot_values_of_the_note() {
    // freedman2014_fit.md, "Spot values", [M/H] = 0: T, P, log k_lowP, log k_highP, k_fit.
    // The note prints 4 decimals for the logs (tolerance 5e-5 + rounding) and 5 significant
    // digits for kappa (relative tolerance 5e-5).
    let spots = [
        (100.0, 1e4, -13.1529, -3.8970, 1.2677e-4),
        (300.0, 1e6, -9.5687, -1.6880, 2.0510e-2),
        (500.0, 1e5, -7.4098, -2.2510, 5.6102e-3),
        (799.0, 1e6, -5.2765, -1.4693, 3.3942e-2),
        (801.0, 1e6, -5.2650, -1.4696, 3.3920e-2),
        (1000.0, 1e6, -4.2572, -1.8574, 1.3942e-2),
        (1000.0, 1e8, -4.2549, -0.6962, 2.0134e-1),
        (2000.0, 1e7, -1.6241, -1.4534, 5.8969e-2),
        (3000.0, 1e8, -2.2870, -0.2603, 5.5427e-1),
    ];
    let fit = Freedman14::default();
    for (t, p, lo, hi, k) in spots {
        let v = fit.eval_pt(f64::log10(p), f64::log10(t), 0.0).unwrap();
        assert_abs_diff_eq!(v.log10_kappa_low_p, lo, epsilon = 5.1e-5);
        assert_abs_diff_eq!(v.log10_kappa_high_p, hi, epsilon = 5.1e-5);
        assert_relative_eq!(10f64.powf(v.log10_kappa), k, max_relative = 5e-5);
    }
}

#[test]
fn fit_against_the_freedman08_table_matches_the_notes_statistics() {
    // The note: over all (T, P) points of the F08 solar table, mean log(fit/table) = +0.021
    // dex, rms = 0.189 dex, max |diff| = 0.57 dex (printed to 3 / 2 decimals).
    let raw = parse_freedman08_raw(
        "Freedman2008_MH0.0_datafile1.txt",
        &data_file("Freedman2008_MH0.0_datafile1.txt"),
    )
    .unwrap();
    let fit = Freedman14 {
        domain: Freedman14Domain::Extrapolate,
        ..Freedman14::default()
    };
    let (mut n, mut s, mut s2, mut mx) = (0usize, 0.0, 0.0, 0.0f64);
    for p in &raw {
        let v = fit
            .eval_pt(p.p_dyn_cm2.log10(), p.t_k.log10(), 0.0)
            .unwrap();
        let d = v.log10_kappa - p.kappa_ross_cm2_g.log10();
        n += 1;
        s += d;
        s2 += d * d;
        mx = mx.max(d.abs());
    }
    let (mean, rms) = (s / n as f64, (s2 / n as f64).sqrt());
    assert_abs_diff_eq!(mean, 0.021, epsilon = 0.0015);
    assert_abs_diff_eq!(rms, 0.189, epsilon = 0.0015);
    assert_abs_diff_eq!(mx, 0.57, epsilon = 0.006);
}

#[test]
fn the_800_k_branch_switch_is_a_step_of_a_few_1e_3_dex() {
    // The note: "continuous to about 1e-3 dex across 800 K". The step itself (warm minus cold
    // coefficient set at exactly 800 K) measures 0.8e-3 ... 4.0e-3 dex over P = 1 ... 3e8
    // dyn/cm2; "about 1e-3" is read as "below 5e-3".
    let fit = Freedman14::default();
    for log_p in [0.0, 2.0, 4.0, 6.0, 8.0, 8.477] {
        let below = fit
            .eval_pt(log_p, f64::log10(800.0 * (1.0 - 1e-12)), 0.0)
            .unwrap();
        let at = fit.eval_pt(log_p, f64::log10(800.0), 0.0).unwrap();
        let jump = (at.log10_kappa - below.log10_kappa).abs();
        assert!(jump > 1e-4 && jump < 5e-3, "log P = {log_p}: jump {jump}");
    }
}

#[test]
fn metallicity_enters_through_c6_and_c13() {
    // Eq. (4): d log k_lowP / d[M/H] = c6 = 0.843; eq. (5): c13 (1/2 + atan((log T - 2.5)/0.2)/pi).
    let fit = Freedman14::default();
    let (lp, lt) = (6.0, f64::log10(1500.0));
    let a = fit.eval_pt(lp, lt, 0.0).unwrap();
    let b = fit.eval_pt(lp, lt, 0.3).unwrap();
    assert_abs_diff_eq!(
        b.log10_kappa_low_p - a.log10_kappa_low_p,
        0.843 * 0.3,
        epsilon = 1e-12
    );
    let s = 0.5 + ((lt - 2.5) / 0.2).atan() / std::f64::consts::PI;
    assert_abs_diff_eq!(
        b.log10_kappa_high_p - a.log10_kappa_high_p,
        0.8321 * 0.3 * s,
        epsilon = 1e-12
    );
    assert_abs_diff_eq!(met_term_high_p(lt).0, 0.8321 * s, epsilon = 1e-15);
}

#[test]
fn ideal_gas_mu_matches_the_freedman08_tables_p_rho_pairs_below_1000_k() {
    // The F08 table lists rho(T, P) for a Lodders (2003) solar gas; below ~1000 K hydrogen is
    // molecular and mu = rho k T / (P m_u) must be 1/(X/2 + Y/4) up to the metals' share
    // (< 1%) and the X, Y of the solar mix (Lodders 2003 proto-solar X = 0.711, Y = 0.274).
    let raw = parse_freedman08_raw(
        "Freedman2008_MH0.0_datafile1.txt",
        &data_file("Freedman2008_MH0.0_datafile1.txt"),
    )
    .unwrap();
    let mu_model = molecular_mu(&Composition {
        x: 0.711,
        y: 0.274,
        z: 0.015,
    });
    let mut n = 0;
    for p in raw.iter().filter(|p| p.t_k <= 1000.0) {
        let mu = p.rho_g_cm3 * K_BOLTZMANN_CGS * p.t_k / (p.p_dyn_cm2 * M_U_CGS);
        assert_relative_eq!(mu, mu_model, max_relative = 0.02);
        n += 1;
    }
    assert!(n > 200);
}

#[test]
fn trait_uses_the_ideal_gas_pressure_and_the_composition_metallicity() {
    let fit = Freedman14::default();
    let comp = Composition {
        x: 0.72,
        y: 0.26,
        z: 0.02,
    }; // [M/H] = 0 with MESA r7623 labels
    let (t, rho) = (1500.0f64, 1e-5f64);
    let p = rho * K_BOLTZMANN_CGS * t / (molecular_mu(&comp) * M_U_CGS);
    let direct = fit.eval_pt(p.log10(), t.log10(), 0.0).unwrap();
    let s = fit.kappa(&comp, rho.ln(), t.ln()).unwrap();
    assert_relative_eq!(
        s.ln_kappa,
        direct.log10_kappa * std::f64::consts::LN_10,
        max_relative = 1e-12
    );
    assert_eq!(s.frac_lowt, 1.0);
}

#[test]
fn strict_domain_is_enforced_and_extrapolate_is_not() {
    let strict = Freedman14::default();
    let free = Freedman14 {
        domain: Freedman14Domain::Extrapolate,
        ..Freedman14::default()
    };
    for (lp, lt) in [
        (6.0, f64::log10(5000.0)),
        (6.0, f64::log10(50.0)),
        (9.0, 3.0),
        (-1.0, 3.0),
    ] {
        assert!(matches!(
            strict.eval_pt(lp, lt, 0.0),
            Err(KapError::OutOfDomain { .. })
        ));
        assert!(free.eval_pt(lp, lt, 0.0).is_ok());
    }
    assert!(matches!(
        free.eval_pt(-2.954, 3.0, 0.0),
        Err(KapError::OutOfDomain { .. })
    ));
    assert!(matches!(
        strict.eval_pt(f64::NAN, 3.0, 0.0),
        Err(KapError::InvalidInput {
            what: "log10_p",
            ..
        })
    ));
}

#[test]
fn the_eq5_met_term_stands_for_the_whole_fits_metallicity_response() {
    // kelvin's Freedman08 Z scaling uses c13 [M/H] (1/2 + atan(..)/pi) alone; over the fitted
    // (T, P) range at CR16's [M/H] = log10(0.03/0.02) it must match the full fit's
    // log10[kappa(met)/kappa(0)] to 0.02 dex (the two metallicity coefficients c6 = 0.843 and
    // c13 = 0.8321 differ by 0.011, and the arctan factor is < 1 below ~10^3 K).
    let fit = Freedman14::default();
    let met = 1.5f64.log10();
    let mut worst = 0.0f64;
    for i in 0..=120 {
        for j in 0..=60 {
            let lt = 1.8751 + (3.6020 - 1.8751) * i as f64 / 120.0;
            let lp = 0.001 + 8.47 * j as f64 / 60.0;
            let a = fit.eval_pt(lp, lt, 0.0).unwrap();
            let b = fit.eval_pt(lp, lt, met).unwrap();
            let d = (b.log10_kappa - a.log10_kappa) - met * met_term_high_p(lt).0;
            worst = worst.max(d.abs());
        }
    }
    assert!(worst < 0.02, "worst {worst}");
    assert!(
        worst > 0.005,
        "the two terms are not identical: worst {worst}"
    );
}
