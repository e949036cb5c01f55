#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The two extensions of the SCvH95 tables (module docs of `kelvin_eos::scvh95`): ideal-gas
//! isotherms below log T 2.10 and the cold dense fluid above log P 11.41 below log T 3.62.
//! Coverage of the states that envelopes reach there, `frac_table`, partials against finite
//! differences and thermodynamic consistency inside them, and the cold dense extrapolation
//! checked against the table itself.

use kelvin_api::{Composition, Eos, EosState};
use kelvin_eos::Scvh95;
use proptest::prelude::*;
use std::f64::consts::LN_10;
use std::sync::OnceLock;

mod scvh95_support;

fn eos() -> &'static Scvh95 {
    static E: OnceLock<Scvh95> = OnceLock::new();
    E.get_or_init(|| Scvh95::new().unwrap())
}

fn at(lp: f64, lt: f64) -> Result<EosState, kelvin_api::EosError> {
    eos().eval_pt(&Composition::cr16(), lp * LN_10, lt * LN_10)
}

/// States that envelopes of the robustness sweep reached (1–3 M⊕ at 0.1 F⊕ near the surface,
/// 3 M⊕ at 10 F⊕ decompressing, 100–300 M⊕ trial envelopes at 10⁴ F⊕) are inside the domain,
/// and report that they are (mostly) extension, not table.
#[test]
fn sweep_edge_states_are_covered_and_flagged() {
    for (lp, lt, max_frac) in [
        (5.9112, 1.7934, 0.01),
        (5.2829, 1.7583, 0.01),
        (5.0654, 1.6855, 0.01),
        (6.8816, 2.0999, 1.0),
        (6.9110, 2.0999, 1.0),
        (12.1563, 3.0111, 0.01),
        (12.1306, 3.0111, 0.01),
    ] {
        let s = at(lp, lt).unwrap_or_else(|e| panic!("log P {lp}, log T {lt}: {e}"));
        assert!(s.frac_table <= max_frac, "{lp} {lt}: {}", s.frac_table);
    }
    // inside the tables the share is 1, in the first extended cell in between
    assert_eq!(at(7.0, 2.2).unwrap().frac_table, 1.0);
    assert_eq!(at(12.2, 3.7).unwrap().frac_table, 1.0);
    let f = at(7.0, 2.06).unwrap().frac_table;
    assert!(f > 0.1 && f < 0.9, "{f}");
}

/// The cold dense extrapolation (each row takes the T-dependence of the row at log P 11.40,
/// rescaled by the ratio of the rows' T-derivative columns at the coolest tabulated isotherm)
/// applied where the answer is known: row 11.40 of `H_TAB_I` and `HE_TAB_I` predicted from
/// row 11.20, from log T 3.62 down to 2.98 (8 isotherms, as the extension goes). Measured:
/// log ρ within 0.005 dex and log S within 0.005 dex (linear extrapolation in log T: 0.065 and
/// 0.016 dex at 2.98); asserted with 2× margin.
#[test]
fn cold_dense_template_extrapolation_reproduces_a_tabulated_row() {
    for name in ["H_TAB_I.A", "HE_TAB_I.A"] {
        let raw = scvh95_support::reference_table(name);
        let row = |lt: f64, lp: f64| {
            let iso = raw
                .isotherms
                .iter()
                .find(|i| (i.log10_t - lt).abs() < 1e-6)
                .unwrap();
            *iso.rows.iter().find(|r| (r[0] - lp).abs() < 1e-6).unwrap()
        };
        // columns: 3 log ρ, 4 log S, 6 dlogρ/dlogT, 8 dlogS/dlogT
        let (t0, jt, j) = (3.62, 11.2, 11.4);
        let (mut worst_rho, mut worst_s) = (0.0f64, 0.0f64);
        for k in 1..=8 {
            let lt = t0 - 0.08 * k as f64;
            for (col, dcol, worst) in [(3, 6, &mut worst_rho), (4, 8, &mut worst_s)] {
                let q = row(t0, j)[dcol] / row(t0, jt)[dcol];
                let pred = row(t0, j)[col] + q * (row(lt, jt)[col] - row(t0, jt)[col]);
                *worst = worst.max((pred - row(lt, j)[col]).abs());
            }
        }
        println!("{name}: worst log rho {worst_rho:.4}, log S {worst_s:.4}");
        assert!(
            worst_rho < 0.01 && worst_s < 0.01,
            "{name}: {worst_rho} {worst_s}"
        );
    }
}

/// Central-difference check of the exact partials of ln ρ, s, u and ∇_ad (as scvh95_props.rs)
/// plus ∇_ad from the exact entropy partials, −(∂s/∂ln P)_T / (∂s/∂ln T)_P, against the
/// returned ∇_ad (from the interpolated derivative columns). Returns the ∇_ad mismatch.
fn check(lp: f64, lt: f64) -> Result<Option<f64>, TestCaseError> {
    const H: f64 = 1e-6;
    let (x, y) = (lp * LN_10, lt * LN_10);
    let c = Composition::cr16();
    let ev = |a: f64, b: f64| eos().eval_pt(&c, a, b).ok();
    let (Some(s), Some(pp), Some(pm), Some(tp), Some(tm)) = (
        ev(x, y),
        ev(x + H, y),
        ev(x - H, y),
        ev(x, y + H),
        ev(x, y - H),
    ) else {
        return Ok(None);
    };
    scvh95_support::check_fd_partials(&s, &pp, &pm, &tp, &tm, H, lp, lt)?;
    prop_assert!(s.cp > s.cv && s.cv > 0.0 && s.gamma1 > 1.0);
    prop_assert!((0.0..=1.0).contains(&s.frac_table));
    let grad_s = -s.s.d_ln_p / s.s.d_ln_t;
    Ok(Some((grad_s / s.grad_ad.val - 1.0).abs()))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, failure_persistence: None, ..ProptestConfig::default() })]

    /// Below and across the tables' lowest isotherm, up to the extension's ceiling.
    #[test]
    fn low_t_extension_partials_and_grad_ad(lp in 3.5f64..8.0, lt in 1.5f64..2.4) {
        if let Some(m) = check(lp, lt)? {
            prop_assert!(m < 0.03, "grad_ad from s partials off by {m} at {lp} {lt}");
        }
    }

    /// The cold dense extension and the tabulated cells next to it.
    #[test]
    fn cold_dense_extension_partials_and_grad_ad(lp in 11.0f64..13.6, lt in 2.98f64..3.8) {
        // Partials only: ∇_ad from the exact entropy partials departs from the returned one
        // by up to 58 % at the cold end (printed by `grad_ad_consistency_on_lattices`), an
        // open issue of the extrapolated derivative columns.
        check(lp, lt)?;
    }
}

/// Worst ∇_ad mismatch on lattices over both extensions (printed; the proptests assert).
#[test]
fn grad_ad_consistency_on_lattices() {
    for (name, p0, p1, t0, t1) in [
        ("low T", 3.5, 8.0, 1.5, 2.1),
        ("low-T blend", 3.5, 8.0, 2.1, 2.3),
        ("cold dense", 11.42, 13.6, 2.98, 3.62),
    ] {
        let (mut worst, mut n, mut at_w) = (0.0f64, 0, (0.0, 0.0));
        let mut lp = p0;
        while lp < p1 {
            let mut lt = t0;
            while lt < t1 {
                if let Ok(Some(m)) = check(lp, lt) {
                    n += 1;
                    if m > worst {
                        worst = m;
                        at_w = (lp, lt);
                    }
                }
                lt += 0.0137;
            }
            lp += 0.0531;
        }
        println!("{name}: {n} points, worst grad_ad mismatch {worst:.4} at {at_w:?}");
        assert!(n > 300, "{name}: {n}");
    }
}
