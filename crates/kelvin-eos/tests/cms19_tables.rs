//! CMS19 / CD21 reader against the published tables.
//!
//! Expected values are the numbers printed in the files (Chabrier, Mazevet & Soubiran 2019;
//! Chabrier & Debras 2021), read here by an independent minimal parser. Every test runs on the
//! slices of the published tables in `tests/data/cms19_slice/` (see its README) and, when
//! `KELVIN_DATA` names a directory with the published tables, on the full tables as well.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod cms19_support;

use std::collections::HashMap;
use std::f64::consts::LN_10;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

use cms19_support::*;
use kelvin_api::constants::{K_BOLTZMANN_CGS, M_U_CGS};
use kelvin_api::{Composition, Eos, EosError};
use kelvin_eos::cms19::{
    mixing_entropy, Cms19, Cms19File, Cms19Grid, Cms19Table, GRAD_AD_FD_STEP, N_P, N_T,
};

/// 1 GPa in dyn cm⁻² (README_DirEOS2019 units).
const GPA: f64 = 1e10;
/// 1 MJ/kg (and MJ/kg/K) in erg/g (erg/g/K).
const MJ_KG: f64 = 1e10;

/// Where a test's tables come from.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum Source {
    /// A slice of the published tables (always present).
    Slice(Slice),
    /// The full published tables in this directory (from `KELVIN_DATA`).
    Full(PathBuf),
}

impl Source {
    fn label(&self) -> String {
        match self {
            Source::Slice(s) => format!("{} slice", s.name()),
            Source::Full(_) => "full tables".into(),
        }
    }

    fn is_full(&self) -> bool {
        matches!(self, Source::Full(_))
    }

    /// The text of one file (a slice file is checked against `SHA256SUMS`; the full tables
    /// are verified against the published checksums when loaded by [`Source::eos`]).
    fn text(&self, file: Cms19File) -> String {
        match self {
            Source::Slice(s) => slice_text(*s, file),
            Source::Full(dir) => {
                let path = dir.join(file.file_name());
                std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            }
        }
    }

    /// Number of rows of every file: the slice's block, or the published 121 × 441.
    fn n_rows(&self) -> usize {
        match self {
            Source::Slice(s) => s.shape().0 * s.shape().1,
            Source::Full(_) => N_T * N_P,
        }
    }

    /// The EOS `table` from this source (the full tables are loaded once per test binary).
    fn eos(&self, table: Cms19Table) -> &'static Cms19 {
        static CACHE: OnceLock<Mutex<HashMap<(Source, Cms19Table), &'static Cms19>>> =
            OnceLock::new();
        let mut c = CACHE.get_or_init(Default::default).lock().unwrap();
        c.entry((self.clone(), table)).or_insert_with(|| {
            let eos = match self {
                Source::Slice(s) => load_slice(*s, table),
                Source::Full(_) => load_full(table).unwrap(),
            };
            Box::leak(Box::new(eos))
        })
    }
}

/// The slices among `slices` that hold `table`, then the full tables when `KELVIN_DATA` names
/// them (otherwise a note on the output).
fn sources(test: &str, slices: &[Slice], table: Cms19Table) -> Vec<Source> {
    let mut v: Vec<Source> = slices
        .iter()
        .filter(|s| s.has(table))
        .map(|s| Source::Slice(*s))
        .collect();
    assert!(!v.is_empty(), "{test}: no slice holds {table:?}");
    match full_tables_dir() {
        Some(dir) => v.push(Source::Full(dir)),
        None => note_no_full_tables(test),
    }
    v
}

type Rows = HashMap<(i64, i64), [f64; 10]>;

/// Independent reader: every non-comment line is ten numbers; keyed by published grid index.
fn read_rows(source: &Source, file: Cms19File) -> &'static Rows {
    static CACHE: OnceLock<Mutex<HashMap<(Source, Cms19File), &'static Rows>>> = OnceLock::new();
    let mut c = CACHE.get_or_init(Default::default).lock().unwrap();
    c.entry((source.clone(), file)).or_insert_with(|| {
        let text = source.text(file);
        let what = format!("{} {}", source.label(), file.file_name());
        let mut rows = Rows::new();
        for line in text.lines().filter(|l| !l.trim_start().starts_with('#')) {
            let v: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            assert_eq!(v.len(), 10, "{what}: {line}");
            let key = (
                ((v[0] - 2.0) / 0.05).round() as i64,
                ((v[1] + 9.0) / 0.05).round() as i64,
            );
            rows.insert(key, v.try_into().unwrap());
        }
        assert_eq!(rows.len(), source.n_rows(), "{what}: row count");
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

/// The slices' files are the ones `SHA256SUMS` records, cut as the README says: each is the
/// block of the published grid its slice names, and the reader sees that block. The README
/// records the published files' checksums, the ones the reader verifies. With the full tables,
/// each slice is recut from them here, line by line, and must be byte-identical.
#[test]
fn slices_match_their_checksums_and_the_published_grid() {
    let sums = recorded_sums();
    let mut expected: Vec<String> = vec!["README_DirEOS2019".into(), "README_DirEOS2021".into()];
    for s in Slice::ALL {
        for f in s.files() {
            expected.push(format!("{}/{}", s.name(), f.file_name()));
        }
    }
    let listed: Vec<String> = sums.iter().map(|(_, r)| r.clone()).collect();
    assert_eq!(listed, expected);
    for (sum, rel) in &sums {
        let path = format!("{SLICE_DIR}/{rel}");
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!(&sha256_hex(&bytes), sum, "{path}");
    }
    let readme = std::fs::read_to_string(format!("{SLICE_DIR}/README.md")).unwrap();
    for f in Cms19File::ALL {
        assert!(
            readme
                .lines()
                .any(|l| l.contains(f.file_name()) && l.contains(f.sha256_v1())),
            "README.md does not record the published SHA-256 of {}",
            f.file_name()
        );
    }
    let full = full_tables_dir();
    if full.is_none() {
        note_no_full_tables("slices_match_their_checksums_and_the_published_grid");
    }
    for s in Slice::ALL {
        let (t, p) = (s.log10_t_range(), s.log10_p_gpa_range());
        for &f in s.files() {
            let text = slice_text(s, f);
            let rows = read_rows(&Source::Slice(s), f);
            let lo = |i: usize| rows.values().map(|r| r[i]).fold(f64::INFINITY, f64::min);
            let hi = |i: usize| {
                rows.values()
                    .map(|r| r[i])
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            let close =
                |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9;
            assert!(
                close((lo(0), hi(0)), t) && close((lo(1), hi(1)), p),
                "{s:?} {f:?}"
            );
            let g = Cms19Grid::parse(f.file_name(), &text).unwrap();
            assert!(close(g.log10_t_range(), t) && close(g.log10_p_gpa_range(), p));
            assert!(!g.is_full_grid());
            if let Some(dir) = &full {
                let original = std::fs::read_to_string(dir.join(f.file_name())).unwrap();
                assert_eq!(recut(&original, t, p), text, "{s:?} {f:?} recut");
            }
        }
    }
}

/// The block of a published file that `make_slice.py` keeps: the first line, the headers of
/// the isotherms in `t` and, under them, the rows with log P in `p` (bounds inclusive).
fn recut(original: &str, t: (f64, f64), p: (f64, f64)) -> String {
    let inside = |v: f64, (a, b): (f64, f64)| v >= a - 1e-6 && v <= b + 1e-6;
    let mut lines = original.split_inclusive('\n');
    let mut out = lines.next().unwrap().to_string();
    let mut keep = false;
    for line in lines {
        if let Some((_, v)) = line.split_once("log T=") {
            keep = inside(v.trim().parse().unwrap(), t);
            if keep {
                out.push_str(line);
            }
        } else if keep {
            let lp: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
            if inside(lp, p) {
                out.push_str(line);
            }
        }
    }
    out
}

/// Reproduces log ρ, log U, log S at every node the EOS accepts, to half a unit in the sixth
/// printed digit; returns (nodes checked, nodes with log ρ ≥ −8).
fn check_nodes(source: &Source, eos: &Cms19, file: Cms19File, comp: Composition) -> (usize, usize) {
    let rows = read_rows(source, file);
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
                "{} {}: node log T = {}, log P = {}: column {} = {want}, got {g}",
                source.label(),
                file.file_name(),
                r[0],
                r[1],
                k + 3
            );
        }
    }
    println!(
        "{} {}: {ok} nodes reproduced ({physical} with log rho >= -8); worst |error| / \
         half-ulp: log rho {:.2e}, log U {:.2e}, log S {:.2e}",
        source.label(),
        file.file_name(),
        worst[0],
        worst[1],
        worst[2]
    );
    (ok, physical)
}

/// Most of the physical part of each table must be usable (the rest is masked by the
/// documented stability rules or touches a masked node).
fn check_usable(source: &Source, (ok, physical): (usize, usize)) {
    assert!(physical > 0, "{}", source.label());
    assert!(
        ok as f64 > 0.8 * physical as f64,
        "{}: {ok} of {physical}",
        source.label()
    );
}

#[test]
fn pure_h_nodes_reproduced_to_table_precision() {
    let comp = Composition::from_y_z(0.0, 0.0).unwrap();
    for src in sources("pure_h_nodes", &Slice::ALL, Cms19Table::Ivl) {
        let n = check_nodes(&src, src.eos(Cms19Table::Ivl), Cms19File::H, comp);
        check_usable(&src, n);
    }
}

#[test]
fn pure_he_nodes_reproduced_to_table_precision() {
    let comp = Composition::from_y_z(1.0, 0.0).unwrap();
    for src in sources("pure_he_nodes", &Slice::ALL, Cms19Table::Ivl) {
        let n = check_nodes(&src, src.eos(Cms19Table::Ivl), Cms19File::He, comp);
        check_usable(&src, n);
    }
}

#[test]
fn cd21_nodes_reproduced_to_table_precision() {
    for src in sources("cd21_nodes", &Slice::ALL, Cms19Table::Cd21) {
        for (file, y) in [
            (Cms19File::Cd21Y0275, 0.275),
            (Cms19File::Cd21Y0292, 0.292),
            (Cms19File::Cd21Y0297, 0.297),
        ] {
            let comp = Composition::from_y_z(y, 0.0).unwrap();
            let n = check_nodes(&src, src.eos(Cms19Table::Cd21), file, comp);
            check_usable(&src, n);
        }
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
    for src in sources("ivl_vs_cd21", &[Slice::Cool], Cms19Table::Cd21) {
        let rows = read_rows(&src, Cms19File::Cd21Y0275);
        let low_p: Vec<&[f64; 10]> = rows.values().filter(|r| r[1] <= -1.5 + 1e-9).collect();
        let (mut n, mut worst) = (0usize, [0.0f64; 3]);
        for r in &low_p {
            let Ok(st) = src
                .eos(Cms19Table::Ivl)
                .eval_pt(&comp, ln_p_of(r), ln_t_of(r))
            else {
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
            "{}: cms19(Y=0.275) vs CD21 Y0275 at log P <= -1.5 GPa: {n} of {} nodes, max |d ln \
             rho| = {:.2e}, max |ds/s| = {:.2e}, max |du/u| = {:.2e}",
            src.label(),
            low_p.len(),
            worst[0],
            worst[1],
            worst[2]
        );
        if src.is_full() {
            assert!(n > 5_000, "only {n} nodes compared");
        } else {
            // The cool slice is all below 10^-3 GPa and physical: every node compares.
            assert_eq!(n, low_p.len());
            assert!(n >= 300, "only {n} nodes compared");
        }
        for w in worst {
            assert!(w < 1e-4, "{worst:?}");
        }
    }
}

/// The mixing entropy in the published tables: s_CD21 − (X s_H + Y s_He) at low pressure,
/// from the files alone, against [`mixing_entropy`] (0.2332 k_B/m_u at Y = 0.275).
#[test]
fn mixing_entropy_is_the_one_in_the_published_tables() {
    for src in sources("mixing_entropy", &[Slice::Cool], Cms19Table::Cd21) {
        let (h, he, mix) = (
            read_rows(&src, Cms19File::H),
            read_rows(&src, Cms19File::He),
            read_rows(&src, Cms19File::Cd21Y0275),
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
            "{}: s_mix from the tables: median {median:.4} k_B/m_u over {} nodes, range \
             {:.4} … {:.4}; formula {ours:.4}",
            src.label(),
            d.len(),
            d[0],
            d[d.len() - 1]
        );
        assert!(d.len() >= if src.is_full() { 3_000 } else { 300 });
        // Rounding of three six-digit entropies of ~10–30 k_B/m_u: ~1e-4 k_B/m_u.
        assert!((median - ours).abs() < 2e-3, "{median} vs {ours}");
    }
    assert!(mixing_entropy(0.0) == 0.0 && mixing_entropy(1.0) == 0.0);
}

/// Analytic partials against central differences of the values, at off-node points: over
/// log T 2.3–5, log P −6…3 GPa of the full tables, and over each slice (its physical part,
/// log P ≥ −2.5 GPa, for the hot one).
///
/// ∇_ad is a ratio of first derivatives of the C¹ interpolant, continuous but with a kink
/// across every isotherm and isobar of the grid, and its partials are central differences
/// with step [`GRAD_AD_FD_STEP`]: within twice that step (in ln T or ln P) of a grid line the
/// two difference quotients see the kink differently, so the ∇_ad partials are checked only
/// farther from the grid lines (the other partials everywhere).
#[test]
fn partials_match_finite_differences() {
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    for src in sources("partials", &Slice::ALL, Cms19Table::Ivl) {
        let ((t0, t1), (p0, p1)) = match &src {
            // At 10^7 K log rho >= -8 (the physical part) needs log P >~ -2.9 GPa.
            Source::Slice(Slice::Hot) => (Slice::Hot.log10_t_range(), (-2.5, -1.5)),
            Source::Slice(s) => (s.log10_t_range(), s.log10_p_gpa_range()),
            Source::Full(_) => ((2.3, 5.0), (-6.0, 3.0)),
        };
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let h = 1e-5;
        // Distance in ln of a log10 value from the nearest grid line (step 0.05).
        let off_grid = |v: f64| (v * 20.0 - (v * 20.0).round()).abs() / 20.0 * LN_10;
        let (mut n, mut n_grad_ad) = (0, 0);
        for _ in 0..400 {
            let log10_t = t0 + (t1 - t0) * rnd();
            let log10_p_gpa = p0 + (p1 - p0) * rnd();
            let (ln_t, ln_p) = (log10_t * LN_10, log10_p_gpa * LN_10 + GPA.ln());
            let e = src.eos(Cms19Table::Ivl);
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
                    "{}: {name} at log T = {log10_t:.4}, log P[GPa] = {log10_p_gpa:.4}: analytic \
                     {an}, FD {fd}",
                    src.label()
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
            if off_grid(log10_t).min(off_grid(log10_p_gpa)) < 2.0 * GRAD_AD_FD_STEP {
                continue;
            }
            n_grad_ad += 1;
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
        println!(
            "{}: {n} points checked, {n_grad_ad} of them for the grad_ad partials",
            src.label()
        );
        assert!(n_grad_ad as f64 > 0.95 * n as f64, "{n_grad_ad} of {n}");
        assert!(
            n > 250,
            "{}: only {n} of 400 points were inside the usable table",
            src.label()
        );
    }
}

#[test]
fn ideal_gas_limit_gives_mu_and_grad_ad() {
    // Hot, dilute, fully ionized H/He (log T = 7, log P = -2 GPa: ρ ~ 1e-6): an ideal gas of
    // nuclei and electrons, μ = 1/(2X/A_H + 3Y/A_He) = 0.6080 for Y = 0.275, ∇_ad = 2/5,
    // Γ₁ = 5/3, χ_ρ = χ_T = 1 (the tables exclude radiation).
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    for src in sources("ideal_gas_limit", &[Slice::Hot], Cms19Table::Ivl) {
        let st = src
            .eos(Cms19Table::Ivl)
            .eval_pt(&comp, -2.0 * LN_10 + GPA.ln(), 7.0 * LN_10)
            .unwrap();
        let mu_ideal = 1.0 / (2.0 * 0.725 / 1.007_825 + 3.0 * 0.275 / 4.002_603);
        println!(
            "{}: mu = {}, grad_ad = {}, gamma1 = {}",
            src.label(),
            st.mu,
            st.grad_ad.val,
            st.gamma1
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
}

#[test]
fn molecular_ideal_gas_limit_gives_mu_and_grad_ad() {
    // Cool, dilute H2/He gas (500 K, 1 bar: ρ ~ 6e-5): an ideal gas of H2 molecules and He
    // atoms, μ = 1/(X/A_H2 + Y/A_He) = 2.3343 for Y = 0.275, χ_ρ = χ_T = 1. With the rotation
    // of H2 classical (c_p = 7/2 k per H2, 5/2 k per He; vibration frozen: θ_vib = 6332 K),
    // ∇_ad = (n_H2 + n_He)/(7/2 n_H2 + 5/2 n_He) = 0.2994; the quantum rotational correction
    // at 500 K (θ_rot = 85 K) is a few per cent of the rotational c_p, so ∇_ad is asserted to
    // 0.005, and Γ₁ = 1/(1 − ∇_ad) of the ideal gas to 1e-3 of it.
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    for src in sources("molecular_ideal_gas_limit", &[Slice::Cool], Cms19Table::Ivl) {
        let st = src
            .eos(Cms19Table::Ivl)
            .eval_pt(&comp, 1e6f64.ln(), 500f64.ln())
            .unwrap();
        let (n_h2, n_he) = (0.725 / (2.0 * 1.007_825), 0.275 / 4.002_603);
        let mu_ideal = 1.0 / (n_h2 + n_he);
        let grad_ad_classical = (n_h2 + n_he) / (3.5 * n_h2 + 2.5 * n_he);
        println!(
            "{}: mu = {} (ideal {mu_ideal:.4}), grad_ad = {} (classical rotor {:.4}), gamma1 = \
             {}, chi_rho = {}, chi_T = {}",
            src.label(),
            st.mu,
            st.grad_ad.val,
            grad_ad_classical,
            st.gamma1,
            st.chi_rho,
            st.chi_t
        );
        assert!(
            (st.mu / mu_ideal - 1.0).abs() < 2e-3,
            "mu {} vs {mu_ideal}",
            st.mu
        );
        assert!(
            (st.grad_ad.val - grad_ad_classical).abs() < 5e-3,
            "grad_ad {}",
            st.grad_ad.val
        );
        assert!((st.chi_rho - 1.0).abs() < 1e-3 && (st.chi_t - 1.0).abs() < 1e-3);
        assert!(
            (st.gamma1 * (1.0 - st.grad_ad.val) - 1.0).abs() < 1e-3,
            "gamma1 {}",
            st.gamma1
        );
    }
}

#[test]
fn cd21_nearest_table_policy() {
    for src in sources("cd21_policy", &[Slice::Cool], Cms19Table::Cd21) {
        let e = src.eos(Cms19Table::Cd21);
        assert_eq!(e.id(), "cd21");
        assert_eq!(src.eos(Cms19Table::Ivl).id(), "cms19");
        // A node inside the tables: log T = 2.5, log P = -3.5 GPa in the cool slice (published
        // indices (10, 110)); log T = 3, log P = -3 GPa (20, 120) in the full tables.
        let (i_t, i_p) = if src.is_full() { (20, 120) } else { (10, 110) };
        let (lt, lp) = (2.0 + 0.05 * i_t as f64, -9.0 + 0.05 * i_p as f64);
        let (ln_p, ln_t) = (lp * LN_10 + GPA.ln(), lt * LN_10);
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
        let r = read_rows(&src, Cms19File::Cd21Y0292)[&(i_t, i_p)];
        assert!((r[0] - lt).abs() < 1e-9 && (r[1] - lp).abs() < 1e-9);
        let st = e
            .eval_pt(
                &Composition::from_y_z(0.293, 0.0).unwrap(),
                ln_p_of(&r),
                ln_t_of(&r),
            )
            .unwrap();
        assert!((st.ln_rho.val / LN_10 - r[2]).abs() <= half_ulp(r[2]));
        // ... and not the 0.297 one, which differs there by more than the rounding.
        let r297 = read_rows(&src, Cms19File::Cd21Y0297)[&(i_t, i_p)];
        assert!((r297[2] - r[2]).abs() > 2.0 * half_ulp(r[2]));
    }
}

#[test]
fn checksums_are_recorded() {
    for src in sources("checksums", &[Slice::Cool], Cms19Table::Cd21) {
        let c = src.eos(Cms19Table::Ivl).checksums();
        assert_eq!(c.len(), 2);
        assert_eq!((c[0].file, c[1].file), (Cms19File::H, Cms19File::He));
        match &src {
            Source::Slice(s) => {
                for k in c {
                    let rel = format!("{}/{}", s.name(), k.file.file_name());
                    assert_eq!(k.sha256_hex, recorded_sha256(&rel));
                    assert_eq!(k.path, slice_path(*s, k.file));
                    assert_eq!(k.size_bytes, std::fs::metadata(&k.path).unwrap().len());
                }
            }
            Source::Full(_) => {
                // sha256sum of the published file TABLE_H_TP_v1.
                assert_eq!(
                    c[0].sha256_hex,
                    "0215333ff5d727e9059dc474ef2b615e3dee62af5a16a2dab037ee181a2ff892"
                );
                assert_eq!(c[1].size_bytes, 8_060_200);
            }
        }
        assert_eq!(src.eos(Cms19Table::Cd21).checksums().len(), 3);
    }
}
