#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Bad input: broken tables, NaN/negative inputs, points outside the domain, bad checksums.

use kelvin_api::{Composition, Eos, EosError};
use kelvin_eos::scvh95::{parse_rho_crit, parse_table, verify_checksums};
use kelvin_eos::Scvh95;
use std::f64::consts::LN_10;

const GOOD: &str = " 2.10  3
  4.00  1.00000E+00  0.00000E+00  -5.7154   8.8910  10.1201  -1.0000   1.0000   0.1687  -0.0530   0.3142
  4.20  1.00000E+00  0.00000E+00  -5.5154   8.8803  10.1201  -1.0000   1.0000   0.1729  -0.0543   0.3144
  4.40  1.00000E+00  0.00000E+00  -5.3154   8.8693  10.1201  -1.0000   1.0000   0.1773  -0.0557   0.3144
 2.18  2
  4.00  1.00000E+00  0.00000E+00  -5.7954   8.9000  10.2000  -1.0000   1.0000   0.1687  -0.0530   0.3142
  4.20  1.00000E+00  0.00000E+00  -5.5954   8.8900  10.2000  -1.0000   1.0000   0.1729  -0.0543   0.3144
";

fn table_err(text: &str) -> (String, usize, String) {
    match parse_table("TEST_TAB", text) {
        Err(EosError::Table {
            table,
            line,
            reason,
        }) => (table, line, reason),
        other => panic!("expected a Table error, got {other:?}"),
    }
}

#[test]
fn a_good_table_parses() {
    let t = parse_table("TEST_TAB", GOOD).unwrap();
    assert_eq!(t.isotherms.len(), 2);
    assert_eq!(t.isotherms[0].rows.len(), 3);
    assert!((t.log10_p_step - 0.2).abs() < 1e-12);
}

#[test]
fn truncated_table_is_a_typed_error_naming_the_table() {
    let cut = &GOOD[..GOOD.rfind("  4.20").unwrap()];
    let (table, _, reason) = table_err(cut);
    assert_eq!(table, "TEST_TAB");
    assert!(
        reason.contains("truncated") && reason.contains("2.18"),
        "{reason}"
    );
}

#[test]
fn malformed_rows_name_the_line() {
    let bad_num = GOOD.replace("-5.5154", "-5.5x54");
    let (_, line, reason) = table_err(&bad_num);
    assert_eq!(line, 3);
    assert!(reason.contains("-5.5x54"), "{reason}");
    let short = GOOD.replace("  -0.0557   0.3144", "");
    let (_, line, reason) = table_err(&short);
    assert_eq!(line, 4);
    assert!(reason.contains("columns"), "{reason}");
    let header = GOOD.replace(" 2.18  2", " 2.18  2  7");
    let (_, line, _) = table_err(&header);
    assert_eq!(line, 5);
    let dec_t = GOOD.replace(" 2.18  2", " 2.05  2");
    let (_, line, reason) = table_err(&dec_t);
    assert_eq!(line, 5);
    assert!(reason.contains("increase"), "{reason}");
    let step = GOOD.replace("  4.40  1.0", "  4.50  1.0");
    let (_, line, reason) = table_err(&step);
    assert_eq!(line, 4);
    assert!(reason.contains("step"), "{reason}");
    let nan = GOOD.replace("8.8693", "NaN");
    let (_, line, _) = table_err(&nan);
    assert_eq!(line, 4);
    assert!(matches!(parse_table("E", ""), Err(EosError::Table { .. })));
    assert!(matches!(
        parse_rho_crit("RHO_CRIT", "  3.54 12.36 -0.09\n"),
        Err(EosError::Table { line: 1, .. })
    ));
}

#[test]
fn checksum_mismatch_is_a_typed_error() {
    let sums = "9b199919d995d8ca84d6aecc3b818aebb963d889a5c195e3ed55f2c26ecc5db0  H_TAB_I.A\n";
    match verify_checksums(sums, &[("H_TAB_I.A", GOOD)]) {
        Err(EosError::Table { table, reason, .. }) => {
            assert_eq!(table, "H_TAB_I.A");
            assert!(reason.contains("SHA-256"));
        }
        other => panic!("{other:?}"),
    }
    assert!(verify_checksums(sums, &[("OTHER", GOOD)]).is_err());
}

#[test]
fn nan_infinite_and_negative_inputs_are_invalid_input() {
    let e = Scvh95::new().unwrap();
    let c = Composition::cr16();
    for (lp, lt) in [
        (f64::NAN, 7.0),
        (20.0, f64::INFINITY),
        (f64::NEG_INFINITY, 7.0),
    ] {
        assert!(matches!(
            e.eval_pt(&c, lp, lt),
            Err(EosError::InvalidInput { .. })
        ));
    }
    assert!(matches!(
        e.eval_rho_t(&c, f64::NAN, 7.0),
        Err(EosError::InvalidInput { .. })
    ));
    match e.eval_rho_t_cgs(&c, -1e-3, 1000.0) {
        Err(EosError::InvalidInput { what, value, .. }) => {
            assert_eq!(what, "rho");
            assert_eq!(value, -1e-3);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        e.eval_rho_t_cgs(&c, 1e-3, 0.0),
        Err(EosError::InvalidInput { .. })
    ));
    let bad = Composition {
        x: 0.5,
        y: 0.2,
        z: 0.1,
    };
    assert!(matches!(
        e.eval_pt(&bad, 20.0, 7.0),
        Err(EosError::Composition { .. })
    ));
}

fn ood(e: &Scvh95, lp: f64, t_k: f64) -> (f64, f64, String) {
    match e.eval_pt(&Composition::cr16(), lp * LN_10, t_k.ln()) {
        Err(EosError::OutOfDomain {
            log10_p,
            log10_t,
            reason,
            ..
        }) => (log10_p, log10_t, reason),
        other => panic!("log P {lp}, T {t_k}: expected OutOfDomain, got {other:?}"),
    }
}

#[test]
fn points_outside_the_domain_are_out_of_domain_errors_naming_point_and_table() {
    let e = Scvh95::new().unwrap();
    // too cold, too hot
    let (lp, _, r) = ood(&e, 5.0, 20.0);
    assert!((lp - 5.0).abs() < 1e-12 && r.contains("log T"), "{r}");
    ood(&e, 10.0, 2.0e7);
    // above the ragged maximum pressure at 300 K (isotherm ends at log P ≈ 10)
    let (_, lt, r) = ood(&e, 12.0, 300.0);
    assert!((lt - 300f64.log10()).abs() < 1e-12);
    assert!(r.contains("H_TAB_I.A") || r.contains("HE_TAB_I.A"), "{r}");
    // cold and dense below the tables' temperature (126 K): the ideal-gas isotherms stop
    // where H₂'s second virial term reaches ≈ 1 % (log P 7.5 at 100 K, 6.0 at 50 K)
    for (lp, t) in [(8.0, 100.0), (6.5, 50.0), (9.0, 120.0)] {
        let (_, _, r) = ood(&e, lp, t);
        assert!(r.contains("H_TAB_I.A") || r.contains("HE_TAB_I.A"), "{r}");
        assert!(r.contains("ideal-gas extension reaches only"), "{r}");
    }
    // the cold dense extension ends 8 isotherms below log T 3.62 (log T 2.98)
    let (_, _, r) = ood(&e, 12.2, 800.0);
    assert!(r.contains("cold dense extension"), "{r}");
    // hot and below the tables' pressure: ionisation
    let (_, _, r) = ood(&e, 2.0, 9000.0);
    assert!(r.contains("ionisation"), "{r}");
}

/// ρ–T inversion returns the pressure that produced ρ (round trip to 1e-9 in ln P).
#[test]
fn rho_t_inversion_round_trips() {
    let e = Scvh95::new().unwrap();
    let c = Composition::cr16();
    for (lp, t) in [
        (2.0, 300.0),
        (4.3, 1000.0),
        (9.0, 3000.0),
        (11.0, 5000.0),
        (16.0, 1e5),
    ] {
        let s = e.eval_pt(&c, lp * LN_10, f64::ln(t)).unwrap();
        let r = e.eval_rho_t(&c, s.ln_rho.val, f64::ln(t)).unwrap();
        assert!(
            (r.ln_p - s.ln_p).abs() < 1e-9,
            "log P {lp}: {} vs {}",
            r.ln_p,
            s.ln_p
        );
        let r2 = e.eval_rho_t_cgs(&c, s.ln_rho.val.exp(), t).unwrap();
        assert!((r2.ln_p - s.ln_p).abs() < 1e-8);
    }
}
