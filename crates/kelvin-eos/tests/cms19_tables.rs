//! CMS19 / CD21 reader against the published tables (`shared/data/eos/cms19`).
//!
//! Expected values are the numbers printed in the files (Chabrier, Mazevet & Soubiran 2019;
//! Chabrier & Debras 2021), read here by an independent minimal parser.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::HashMap;
use std::f64::consts::LN_10;
use std::sync::OnceLock;

use kelvin_api::constants::{K_BOLTZMANN_CGS, M_U_CGS};
use kelvin_api::{Composition, Eos, EosError};
use kelvin_eos::cms19::{mixing_entropy, Cms19, Cms19File, Cms19Table};

const DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/eos/cms19"
);
/// 1 GPa in dyn cm⁻² (README_DirEOS2019 units).
const GPA: f64 = 1e10;
/// 1 MJ/kg (and MJ/kg/K) in erg/g (erg/g/K).
const MJ_KG: f64 = 1e10;

fn data_dir() -> &'static str {
    assert!(
        std::path::Path::new(DIR).is_dir(),
        "CMS19 test data missing: expected the tables in {DIR} (shared/data/eos/cms19)"
    );
    DIR
}

fn ivl() -> &'static Cms19 {
    static E: OnceLock<Cms19> = OnceLock::new();
    E.get_or_init(|| Cms19::from_dir(data_dir(), Cms19Table::Ivl).expect("load cms19"))
}

fn cd21() -> &'static Cms19 {
    static E: OnceLock<Cms19> = OnceLock::new();
    E.get_or_init(|| Cms19::from_dir(data_dir(), Cms19Table::Cd21).expect("load cd21"))
}

type Rows = HashMap<(i64, i64), [f64; 10]>;

/// Independent reader: every non-comment line is ten numbers; keyed by grid index.
fn read_rows(file: Cms19File) -> &'static Rows {
    static CACHE: OnceLock<std::sync::Mutex<HashMap<Cms19File, &'static Rows>>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    let mut c = cache.lock().unwrap();
    c.entry(file).or_insert_with(|| {
        let path = format!("{}/{}", data_dir(), file.file_name());
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("CMS19 test data missing or unreadable: {path}: {e}"));
        let mut rows = Rows::new();
        for line in text.lines().filter(|l| !l.trim_start().starts_with('#')) {
            let v: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            assert_eq!(v.len(), 10, "{path}: {line}");
            let key = (
                ((v[0] - 2.0) / 0.05).round() as i64,
                ((v[1] + 9.0) / 0.05).round() as i64,
            );
            rows.insert(key, v.try_into().unwrap());
        }
        assert_eq!(rows.len(), 121 * 441, "{path}: row count");
        Box::leak(Box::new(rows))
    })
}

/// Half a unit in the last printed digit of a value printed as ±0.dddddd E±xx.
fn half_ulp(v: f64) -> f64 {
    if v == 0.0 {
        return 0.5e-6;
    }
    0.5e-6 * 10f64.powi(v.abs().log10().floor() as i32 + 1)
}

fn ln_p_of(r: &[f64; 10]) -> f64 {
    r[1] * LN_10 + GPA.ln()
}

fn ln_t_of(r: &[f64; 10]) -> f64 {
    r[0] * LN_10
}

/// Reproduces log ρ, log U, log S at every node the EOS accepts, to half a unit in the sixth
/// printed digit; returns (nodes checked, nodes with log ρ ≥ −8).
fn check_nodes(eos: &Cms19, file: Cms19File, comp: Composition) -> (usize, usize) {
    let rows = read_rows(file);
    let (mut ok, mut physical) = (0usize, 0usize);
    let mut worst = [0.0f64; 3];
    for r in rows.values() {
        if r[2] >= -8.0 {
            physical += 1;
        }
        let Ok(st) = eos.eval_pt(&comp, ln_p_of(r), ln_t_of(r)) else {
            continue;
        };
        ok += 1;
        let got = [
            st.ln_rho.val / LN_10,
            (st.u.val / MJ_KG).log10(),
            (st.s.val / MJ_KG).log10(),
        ];
        for (k, (g, want)) in got.iter().zip([r[2], r[3], r[4]]).enumerate() {
            let d = (g - want).abs();
            worst[k] = worst[k].max(d / half_ulp(want));
            assert!(
                d <= half_ulp(want),
                "{}: node log T = {}, log P = {}: column {} = {want}, got {g}",
                file.file_name(),
                r[0],
                r[1],
                k + 3
            );
        }
    }
    println!(
        "{}: {ok} nodes reproduced ({physical} with log rho >= -8); worst |error| / half-ulp: \
         log rho {:.2e}, log U {:.2e}, log S {:.2e}",
        file.file_name(),
        worst[0],
        worst[1],
        worst[2]
    );
    (ok, physical)
}

#[test]
fn pure_h_nodes_reproduced_to_table_precision() {
    let comp = Composition::from_y_z(0.0, 0.0).unwrap();
    let (ok, physical) = check_nodes(ivl(), Cms19File::H, comp);
    // Most of the physical part of the table must be usable (the rest is masked by the
    // documented stability rules or touches a masked node).
    assert!(ok as f64 > 0.8 * physical as f64, "{ok} of {physical}");
}

#[test]
fn pure_he_nodes_reproduced_to_table_precision() {
    let comp = Composition::from_y_z(1.0, 0.0).unwrap();
    let (ok, physical) = check_nodes(ivl(), Cms19File::He, comp);
    assert!(ok as f64 > 0.8 * physical as f64, "{ok} of {physical}");
}

#[test]
fn cd21_nodes_reproduced_to_table_precision() {
    for (file, y) in [
        (Cms19File::Cd21Y0275, 0.275),
        (Cms19File::Cd21Y0292, 0.292),
        (Cms19File::Cd21Y0297, 0.297),
    ] {
        let comp = Composition::from_y_z(y, 0.0).unwrap();
        let (ok, physical) = check_nodes(cd21(), file, comp);
        assert!(ok as f64 > 0.8 * physical as f64, "{ok} of {physical}");
    }
}

/// CD21 differs from the CMS19 additive-volume mixture only where the H–He interactions of
/// the QMD simulations apply (dense, 0.1 GPa ≲ P ≲ 10⁴ GPa; at 0.1 GPa and T ≈ 500 K the
/// two already differ by 2e-3). At P ≤ 10^-1.5 GPa the published CD21
/// Y = 0.275 table must equal the additive-volume mixture of the published H and He tables
/// (with the ideal mixing entropy) to the rounding of three six-digit tables (~1e-5).
#[test]
fn ivl_mixture_matches_cd21_y0275_where_interactions_vanish() {
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    let rows = read_rows(Cms19File::Cd21Y0275);
    let (mut n, mut worst) = (0usize, [0.0f64; 3]);
    for r in rows.values().filter(|r| r[1] <= -1.5 + 1e-9) {
        let Ok(st) = ivl().eval_pt(&comp, ln_p_of(r), ln_t_of(r)) else {
            continue;
        };
        n += 1;
        let rel = [
            (st.ln_rho.val - r[2] * LN_10).abs(),
            (st.s.val / (10f64.powf(r[4]) * MJ_KG) - 1.0).abs(),
            (st.u.val / (10f64.powf(r[3]) * MJ_KG) - 1.0).abs(),
        ];
        for k in 0..3 {
            worst[k] = worst[k].max(rel[k]);
        }
    }
    println!(
        "cms19(Y=0.275) vs CD21 Y0275 at log P <= -1.5 GPa: {n} nodes, max |d ln rho| = {:.2e}, \
         max |ds/s| = {:.2e}, max |du/u| = {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(n > 5_000, "only {n} nodes compared");
    for w in worst {
        assert!(w < 1e-4, "{worst:?}");
    }
}

/// The mixing entropy in the published tables: s_CD21 − (X s_H + Y s_He) at low pressure,
/// from the files alone, against [`mixing_entropy`] (0.2332 k_B/m_u at Y = 0.275).
#[test]
fn mixing_entropy_is_the_one_in_the_published_tables() {
    let (h, he, mix) = (
        read_rows(Cms19File::H),
        read_rows(Cms19File::He),
        read_rows(Cms19File::Cd21Y0275),
    );
    let (y, x) = (0.275, 0.725);
    let kb_mu = K_BOLTZMANN_CGS / M_U_CGS;
    let mut d: Vec<f64> = mix
        .iter()
        .filter(|(_, r)| r[1] <= -1.5 + 1e-9 && r[2] >= -6.0 && r[0] <= 5.0)
        .map(|(k, r)| {
            let s = |row: &[f64; 10]| 10f64.powf(row[4]) * MJ_KG;
            (s(r) - x * s(&h[k]) - y * s(&he[k])) / kb_mu
        })
        .collect();
    d.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let median = d[d.len() / 2];
    let ours = mixing_entropy(y) / kb_mu;
    println!(
        "s_mix from the tables: median {median:.4} k_B/m_u over {} nodes; formula {ours:.4}",
        d.len()
    );
    // Rounding of three six-digit entropies of ~10–30 k_B/m_u: ~1e-4 k_B/m_u.
    assert!((median - ours).abs() < 2e-3, "{median} vs {ours}");
    assert!(mixing_entropy(0.0) == 0.0 && mixing_entropy(1.0) == 0.0);
}

/// Analytic partials against central differences of the values, at off-node points.
#[test]
fn partials_match_finite_differences() {
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let h = 1e-5;
    let mut n = 0;
    for _ in 0..400 {
        let log10_t = 2.3 + 2.7 * rnd();
        let log10_p_gpa = -6.0 + 9.0 * rnd();
        let (ln_t, ln_p) = (log10_t * LN_10, log10_p_gpa * LN_10 + GPA.ln());
        let e = ivl();
        let (Ok(c), Ok(pp), Ok(pm), Ok(tp), Ok(tm)) = (
            e.eval_pt(&comp, ln_p, ln_t),
            e.eval_pt(&comp, ln_p + h, ln_t),
            e.eval_pt(&comp, ln_p - h, ln_t),
            e.eval_pt(&comp, ln_p, ln_t + h),
            e.eval_pt(&comp, ln_p, ln_t - h),
        ) else {
            continue;
        };
        n += 1;
        let check = |name: &str, an: f64, fd: f64, scale: f64| {
            let tol = 1e-4 * an.abs().max(scale);
            assert!(
                (an - fd).abs() <= tol,
                "{name} at log T = {log10_t:.4}, log P[GPa] = {log10_p_gpa:.4}: analytic {an}, FD {fd}"
            );
        };
        let fd = |a: f64, b: f64| (a - b) / (2.0 * h);
        check(
            "dlnrho/dlnP",
            c.ln_rho.d_ln_p,
            fd(pp.ln_rho.val, pm.ln_rho.val),
            0.1,
        );
        check(
            "dlnrho/dlnT",
            c.ln_rho.d_ln_t,
            fd(tp.ln_rho.val, tm.ln_rho.val),
            0.1,
        );
        check(
            "ds/dlnP",
            c.s.d_ln_p,
            fd(pp.s.val, pm.s.val),
            0.01 * c.s.val,
        );
        check(
            "ds/dlnT",
            c.s.d_ln_t,
            fd(tp.s.val, tm.s.val),
            0.01 * c.s.val,
        );
        check(
            "du/dlnP",
            c.u.d_ln_p,
            fd(pp.u.val, pm.u.val),
            0.01 * c.u.val,
        );
        check(
            "du/dlnT",
            c.u.d_ln_t,
            fd(tp.u.val, tm.u.val),
            0.01 * c.u.val,
        );
        check(
            "dgrad_ad/dlnP",
            c.grad_ad.d_ln_p,
            fd(pp.grad_ad.val, pm.grad_ad.val),
            0.01,
        );
        check(
            "dgrad_ad/dlnT",
            c.grad_ad.d_ln_t,
            fd(tp.grad_ad.val, tm.grad_ad.val),
            0.01,
        );
    }
    println!("{n} points checked");
    assert!(
        n > 250,
        "only {n} of 400 points were inside the usable table"
    );
}

#[test]
fn ideal_gas_limit_gives_mu_and_grad_ad() {
    // Hot, dilute, fully ionized H/He (log T = 7, log P = -2 GPa: ρ ~ 1e-6): an ideal gas of
    // nuclei and electrons, μ = 1/(2X/A_H + 3Y/A_He) = 0.6080 for Y = 0.275, ∇_ad = 2/5,
    // Γ₁ = 5/3, χ_ρ = χ_T = 1 (the tables exclude radiation).
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    let st = ivl()
        .eval_pt(&comp, -2.0 * LN_10 + GPA.ln(), 7.0 * LN_10)
        .unwrap();
    let mu_ideal = 1.0 / (2.0 * 0.725 / 1.007_825 + 3.0 * 0.275 / 4.002_603);
    println!(
        "mu = {}, grad_ad = {}, gamma1 = {}",
        st.mu, st.grad_ad.val, st.gamma1
    );
    assert!(
        (st.mu / mu_ideal - 1.0).abs() < 2e-3,
        "mu {} vs {mu_ideal}",
        st.mu
    );
    assert!(
        (st.grad_ad.val - 0.4).abs() < 5e-3,
        "grad_ad {}",
        st.grad_ad.val
    );
    assert!((st.gamma1 - 5.0 / 3.0).abs() < 1e-2, "gamma1 {}", st.gamma1);
    assert!((st.chi_rho - 1.0).abs() < 5e-3 && (st.chi_t - 1.0).abs() < 5e-3);
}

#[test]
fn cd21_nearest_table_policy() {
    let e = cd21();
    assert_eq!(e.id(), "cd21");
    assert_eq!(ivl().id(), "cms19");
    let (ln_p, ln_t) = (-3.0 * LN_10 + GPA.ln(), 3.0 * LN_10);
    // Y = 0.25 is 0.025 from the nearest table: refused.
    let c = Composition::from_y_z(0.25, 0.0).unwrap();
    assert!(matches!(
        e.eval_pt(&c, ln_p, ln_t),
        Err(EosError::Composition { eos: "cd21", .. })
    ));
    // CR16 Y = 0.25, Z = 0.03 → Y_eff = 0.28 → the Y = 0.275 table.
    let a = e.eval_pt(&Composition::cr16(), ln_p, ln_t).unwrap();
    let b = e
        .eval_pt(&Composition::from_y_z(0.275, 0.0).unwrap(), ln_p, ln_t)
        .unwrap();
    assert_eq!(a.ln_rho.val, b.ln_rho.val);
    // Y = 0.293 → the 0.292 table, whose node value is printed in the file.
    let r = read_rows(Cms19File::Cd21Y0292)[&(20, 120)];
    let st = e
        .eval_pt(
            &Composition::from_y_z(0.293, 0.0).unwrap(),
            ln_p_of(&r),
            ln_t_of(&r),
        )
        .unwrap();
    assert!((st.ln_rho.val / LN_10 - r[2]).abs() <= half_ulp(r[2]));
}

#[test]
fn checksums_are_recorded() {
    let c = ivl().checksums();
    assert_eq!(c.len(), 2);
    assert_eq!(c[0].file, Cms19File::H);
    // sha256sum of the published file (shared/data/eos/cms19/TABLE_H_TP_v1).
    assert_eq!(
        c[0].sha256_hex,
        "0215333ff5d727e9059dc474ef2b615e3dee62af5a16a2dab037ee181a2ff892"
    );
    assert_eq!(c[1].size_bytes, 8_060_200);
    assert_eq!(cd21().checksums().len(), 3);
}
