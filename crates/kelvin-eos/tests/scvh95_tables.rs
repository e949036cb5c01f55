#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Table-point tests: pure-H (X = 1) and pure-He (Y = 1) evaluations reproduce the SCvH95
//! entries read independently from the files in data/scvh95/ (checked against their
//! SHA-256 by `scvh95_support`).

mod scvh95_support;
use kelvin_api::{Composition, Eos};
use kelvin_eos::scvh95::parse::*;
use kelvin_eos::{PptTreatment, Scvh95, Scvh95Options};
use scvh95_support::*;
use std::f64::consts::LN_10;

fn pure_h() -> Composition {
    Composition {
        x: 1.0,
        y: 0.0,
        z: 0.0,
    }
}
fn pure_he() -> Composition {
    Composition {
        x: 0.0,
        y: 1.0,
        z: 0.0,
    }
}

/// Nodes outside the ideal-gas blend (log P ≥ 4.6, log T ≥ 2.26) reproduce log ρ, log S and
/// log U to the tables' printed precision (half a unit of the 4th decimal: 5e-5, plus 1e-9
/// for round-off), for every node the interpolant covers.
fn check_nodes(eos: &Scvh95, comp: &Composition, table: &str) {
    let raw = reference_table(table);
    let (mut n, mut covered, mut worst) = (0usize, 0usize, [0f64; 3]);
    for iso in &raw.isotherms {
        for r in &iso.rows {
            if r[COL_LOG_P] < 4.6 || iso.log10_t < 2.26 {
                continue;
            }
            n += 1;
            let Ok(st) = eos.eval_pt(comp, r[COL_LOG_P] * LN_10, iso.log10_t * LN_10) else {
                continue;
            };
            covered += 1;
            let got = [st.ln_rho.val / LN_10, st.s.val.log10(), st.u.val.log10()];
            let want = [r[COL_LOG_RHO], r[COL_LOG_S], r[COL_LOG_U]];
            for k in 0..3 {
                let d = (got[k] - want[k]).abs();
                worst[k] = worst[k].max(d);
                assert!(
                    d <= 5e-5 + 1e-9,
                    "{table} log T {} log P {}: column {k} {} vs table {}",
                    iso.log10_t,
                    r[COL_LOG_P],
                    got[k],
                    want[k]
                );
            }
        }
    }
    println!("{table}: {covered}/{n} nodes covered, worst |Δ| (log rho, log S, log U) = {worst:?}");
    // Only nodes on the ragged top edge next to a shorter isotherm are not covered.
    assert!(
        covered as f64 > 0.95 * n as f64,
        "{covered} of {n} nodes covered"
    );
}

#[test]
fn pure_hydrogen_reproduces_h_tab_i_nodes() {
    let eos = Scvh95::with_options(Scvh95Options {
        ppt: PptTreatment::Smoothed,
        ..Default::default()
    })
    .unwrap();
    check_nodes(&eos, &pure_h(), "H_TAB_I.A");
}

#[test]
fn pure_helium_reproduces_he_tab_i_nodes() {
    check_nodes(&Scvh95::new().unwrap(), &pure_he(), "HE_TAB_I.A");
}

/// ∇_ad computed from the entropy derivative columns, −(dlogS/dlogP)/(dlogS/dlogT), against
/// the tabulated ∇_ad column. Tolerance: propagated print rounding of the two columns
/// (±5e-5 each) plus 5e-5 on ∇_ad itself, times 2.
#[test]
fn grad_ad_from_entropy_derivatives_matches_the_grad_ad_column() {
    let eos = Scvh95::new().unwrap();
    for (table, comp) in [("HE_TAB_I.A", pure_he()), ("H_TAB_I.A", pure_h())] {
        let raw = reference_table(table);
        let (mut n, mut bad, mut worst) = (0, 0, 0f64);
        for iso in &raw.isotherms {
            for r in &iso.rows {
                if r[COL_LOG_P] < 4.6 || iso.log10_t < 2.26 {
                    continue;
                }
                let in_ppt_box = (3.54..4.82).contains(&iso.log10_t)
                    && r[COL_LOG_P] > 10.5
                    && r[COL_LOG_P] < 14.1;
                if table.starts_with("H_") && in_ppt_box {
                    continue; // phase tables there (checked in scvh95_ppt.rs)
                }
                let Ok(st) = eos.eval_pt(&comp, r[COL_LOG_P] * LN_10, iso.log10_t * LN_10) else {
                    continue;
                };
                n += 1;
                let (sp, stt, g) = (r[COL_DS_DP], r[COL_DS_DT], r[COL_GRAD_AD]);
                let tol = 2.0 * (g.abs() * (5e-5 / sp.abs() + 5e-5 / stt.abs()) + 5e-5);
                let d = (st.grad_ad.val - g).abs();
                worst = worst.max(d / tol);
                if d > tol {
                    bad += 1;
                    println!(
                        "{table} {} {}: {} vs {g} (tol {tol:.1e})",
                        iso.log10_t, r[0], st.grad_ad.val
                    );
                }
            }
        }
        println!("{table}: {n} nodes, {bad} outside tolerance, worst |Δ|/tol = {worst:.2}");
        assert!(n > 1000);
        assert_eq!(bad, 0);
    }
}

/// Between two nodes of an isotherm (same T) the interpolant is the cubic Hermite through
/// the two table values with the table's own derivative columns as slopes, so at the midpoint
/// it equals the neighbours' average plus h (m₀ − m₁)/8 (m = dlog/dlogP columns, h = 0.2):
/// checked to 1e-9 with the expected value built from table entries only; and it stays within
/// 0.01 dex of the plain average.
#[test]
fn midpoints_follow_the_hermite_cubic_of_the_table_entries() {
    let eos = Scvh95::new().unwrap();
    let raw = reference_table("HE_TAB_I.A");
    let mut n = 0;
    for w in raw.isotherms.iter() {
        if w.log10_t < 2.26 {
            continue;
        }
        for k in 0..w.rows.len() - 1 {
            let (a, b) = (&w.rows[k], &w.rows[k + 1]);
            if a[COL_LOG_P] < 4.6 {
                continue;
            }
            let lp = 0.5 * (a[COL_LOG_P] + b[COL_LOG_P]);
            let h = b[COL_LOG_P] - a[COL_LOG_P];
            let Ok(st) = eos.eval_pt(&pure_he(), lp * LN_10, w.log10_t * LN_10) else {
                continue;
            };
            for (col, dcol, got) in [
                (COL_LOG_RHO, COL_DRHO_DP, st.ln_rho.val / LN_10),
                (COL_LOG_S, COL_DS_DP, st.s.val.log10()),
            ] {
                let avg = 0.5 * (a[col] + b[col]);
                let want = avg + h * (a[dcol] - b[dcol]) / 8.0;
                assert!(
                    (got - want).abs() <= 1e-9,
                    "log T {} log P {lp}: col {col} {got} vs Hermite midpoint {want}",
                    w.log10_t
                );
                assert!((got - avg).abs() < 0.01);
                n += 1;
            }
        }
    }
    assert!(n > 3000, "{n}");
}

/// Maxwell relation of the tables, (∂s/∂ln P)_T = (P/ρT)(∂ln ρ/∂ln T)_P, checked through the
/// returned state: equivalent to Γ₁ = χ_ρ c_p / c_v. For log T ≤ 4.0 and log P ≤ 11
/// (molecular, dissociation and onset of ionisation: the sub-Neptune envelope regime) it holds
/// to 1.5 % at every pure-H and pure-He node (measured worst: 0.9 % H, 0.3 % He). In the
/// pressure-dissociation/-ionisation region that SCvH95 bridge by interpolation the tables
/// themselves are less consistent (He: up to 18 % near log T 5, log P 12); those nodes are only
/// counted and printed.
#[test]
fn maxwell_relation_holds_at_table_nodes() {
    let eos = Scvh95::new().unwrap();
    for (table, comp) in [("HE_TAB_I.A", pure_he()), ("H_TAB_I.A", pure_h())] {
        let raw = reference_table(table);
        let (mut n, mut worst, mut n_hot, mut bad_hot, mut worst_hot) = (0, 0f64, 0, 0, 0f64);
        for iso in &raw.isotherms {
            for r in &iso.rows {
                if r[COL_LOG_P] < 4.6 || iso.log10_t < 2.26 {
                    continue;
                }
                let Ok(st) = eos.eval_pt(&comp, r[COL_LOG_P] * LN_10, iso.log10_t * LN_10) else {
                    continue;
                };
                let rel = (st.gamma1 / (st.chi_rho * st.cp / st.cv) - 1.0).abs();
                if iso.log10_t <= 4.0 && r[COL_LOG_P] <= 11.0 {
                    n += 1;
                    worst = worst.max(rel);
                    assert!(
                        rel <= 0.015,
                        "{table} log T {} log P {}: Maxwell mismatch {rel:.3}",
                        iso.log10_t,
                        r[COL_LOG_P]
                    );
                } else {
                    n_hot += 1;
                    worst_hot = worst_hot.max(rel);
                    if rel > 0.02 {
                        bad_hot += 1;
                    }
                }
            }
        }
        println!(
            "{table}: log T <= 4, log P <= 11: {n} nodes, worst {worst:.4}; hotter: {bad_hot} of {n_hot} > 2 %, \
             worst {worst_hot:.3}"
        );
        assert!(n > 500);
    }
}

/// Every file listed in `data/scvh95/SHA256SUMS` (the published files' digests, see the README
/// there) is present with those bytes, and the list covers the five tables and the README.
#[test]
fn reference_files_match_their_recorded_sha256() {
    let sums = std::fs::read_to_string(format!("{SCVH_DIR}/SHA256SUMS")).unwrap();
    let names: Vec<&str> = sums
        .lines()
        .map(|l| l.split_once("  ").unwrap().1)
        .collect();
    assert_eq!(
        names,
        [
            "H_TAB_I.A",
            "HE_TAB_I.A",
            "H_TAB_P1.A",
            "H_TAB_P2.A",
            "RHO_CRIT",
            "README.scvh"
        ]
    );
    for name in names {
        assert!(!reference_text(name).is_empty(), "{name}");
    }
}
