//! CR16 §4.1 / Table 4: the quadratic radius fit (Chen & Rogers 2016, ApJ 831, 180, Eq. 5).
//!
//! Expected values come from the paper: its Table 4 (the LaTeX source of the table, copied to
//! `tests/data/`, and the transcribed CSV in `reference/`) and its Tables 2 and 3 (radii at
//! 10 Gyr). Every file is checked against its recorded SHA-256 first.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
// Parallel arrays (coefficients, errors, names) are indexed by k on purpose.
#![allow(clippy::needless_range_loop)]

use kelvin_experiments::table4::fit::{
    compare, comparison_markdown, design_row, fit, parse_table4, predict_radius_checked,
    predict_radius_rearth, read_table4, CoreKindForFit, FitError, FitSample, Table4,
    COEFFICIENT_NAMES, N_PARAMS,
};
use std::path::Path;

mod checksums;

const TABLE4_CSV: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../reference/table4_fit_coefficients.csv"
);
const TABLE2_CSV: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../reference/table2_rocky_10gyr_radii.csv"
);
const TABLE3_CSV: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../reference/table3_icerock_10gyr_radii.csv"
);
/// Table 4 as typeset: the `deluxetable` of the paper's LaTeX source (provenance in
/// `tests/data/README.md`).
const PAPER_TABLE4_TEX: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/chen-rogers-2016_table4.tex"
);
const REFERENCE_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../reference");
const TEST_DATA_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");

fn paper_tables() -> (Table4, Table4) {
    assert!(
        Path::new(TABLE4_CSV).is_file(),
        "reference file missing: {TABLE4_CSV}"
    );
    read_table4(Path::new(TABLE4_CSV)).expect("Table 4 CSV parses")
}

/// The paper's tables in `reference/` and the LaTeX excerpt in `tests/data/` against their
/// `SHA256SUMS`.
#[test]
fn data_files_match_their_recorded_sha256() {
    let reference = checksums::check_sha256sums(Path::new(REFERENCE_DIR));
    for name in [
        "table1_jovian_radii.csv",
        "table2_rocky_10gyr_radii.csv",
        "table3_icerock_10gyr_radii.csv",
        "table4_fit_coefficients.csv",
    ] {
        assert!(reference.iter().any(|n| n == name), "{name} not listed");
    }
    let data = checksums::check_sha256sums(Path::new(TEST_DATA_DIR));
    assert_eq!(data, ["chen-rogers-2016_table4.tex"]);
}

/// The grid of the synthetic tests: every axis spans the CR16 §4.1 validity range, endpoints
/// included, 8 × 8 × 5 × 5 = 1600 points.
fn validity_grid() -> Vec<(f64, f64, f64, f64)> {
    let masses = [1.0, 1.5, 2.4, 3.6, 5.5, 8.5, 13.0, 20.0];
    let f_envs = [1e-4, 3e-4, 1e-3, 3e-3, 0.01, 0.03, 0.1, 0.2];
    let fluxes = [4.0, 10.0, 30.0, 100.0, 400.0];
    let ages = [0.1, 0.3, 1.0, 3.0, 10.0];
    let mut g = Vec::new();
    for &m in &masses {
        for &f in &f_envs {
            for &s in &fluxes {
                for &t in &ages {
                    g.push((m, f, s, t));
                }
            }
        }
    }
    g
}

/// 64-bit LCG (Knuth's MMIX constants) + Box–Muller: deterministic standard normal deviates.
struct Gauss {
    state: u64,
    spare: Option<f64>,
}

impl Gauss {
    fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }
    fn uniform(&mut self) -> f64 {
        self.state = self
            .state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        // Top 53 bits, shifted into (0, 1].
        ((self.state >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let th = 2.0 * std::f64::consts::PI * u2;
        self.spare = Some(r * th.sin());
        r * th.cos()
    }
}

fn synthetic_samples(truth: &Table4, noise_dex: f64, rng: &mut Gauss) -> Vec<FitSample> {
    validity_grid()
        .into_iter()
        .map(|(m, f, s, t)| {
            let r_core = CoreKindForFit::Rocky.core_radius_rearth(m, f);
            let r_clean =
                predict_radius_rearth(&truth.coefficients, CoreKindForFit::Rocky, m, f, s, t);
            let noise = noise_dex * rng.normal();
            FitSample {
                mass_mearth: m,
                f_env: f,
                flux_fearth: s,
                age_gyr: t,
                radius_rearth: r_core + (r_clean - r_core) * 10f64.powf(noise),
                core: CoreKindForFit::Rocky,
                core_radius_rearth: None,
            }
        })
        .collect()
}

/// The CSV matches the LaTeX source of CR16 Table 4 value by value.
#[test]
fn table4_csv_matches_paper_latex() {
    let (rocky, icerock) = paper_tables();
    let tex = std::fs::read_to_string(PAPER_TABLE4_TEX)
        .unwrap_or_else(|e| panic!("paper excerpt missing: {PAPER_TABLE4_TEX}: {e}"));
    let start = tex.find("\\tablenum{4}").expect("Table 4 in the LaTeX");
    let body = &tex[start..];
    let mut n = 0;
    for line in body.lines() {
        let Some(rest) = line.trim().strip_prefix("$c_") else {
            continue;
        };
        let (idx, rest) = rest.split_once('$').unwrap();
        let name = format!("c_{}", idx.trim_matches(|c| c == '{' || c == '}'));
        let nums: Vec<f64> = rest
            .replace("\\pm", " ")
            .replace(['$', '&', '\\'], " ")
            .split_whitespace()
            .map(|w| w.parse::<f64>().unwrap())
            .collect();
        assert_eq!(nums.len(), 4, "{line}");
        let k = COEFFICIENT_NAMES.iter().position(|c| *c == name).unwrap();
        assert_eq!(rocky.coefficients.values[k], nums[0], "{name}");
        assert_eq!(rocky.errors.values[k], nums[1], "{name}");
        assert_eq!(icerock.coefficients.values[k], nums[2], "{name}");
        assert_eq!(icerock.errors.values[k], nums[3], "{name}");
        n += 1;
        if n == N_PARAMS {
            break;
        }
    }
    assert_eq!(n, N_PARAMS);
    // The two summary rows, e.g. "adjusted $R^2$ & 0.993 & 0.987 \\".
    let summary = |label: &str| -> (f64, f64) {
        let line = body
            .lines()
            .find(|l| l.trim().starts_with(label))
            .unwrap_or_else(|| panic!("no {label:?} row in Table 4"));
        let nums: Vec<f64> = line.trim()[label.len()..]
            .replace(['&', '\\'], " ")
            .split_whitespace()
            .map(|w| w.parse::<f64>().unwrap())
            .collect();
        assert_eq!(nums.len(), 2, "{line}");
        (nums[0], nums[1])
    };
    assert_eq!(
        summary("adjusted $R^2$"),
        (rocky.adjusted_r_squared, icerock.adjusted_r_squared)
    );
    assert_eq!(summary("rms error"), (rocky.rms_dex, icerock.rms_dex));
    assert_eq!(rocky.adjusted_r_squared, 0.993);
    assert_eq!(icerock.adjusted_r_squared, 0.987);
    assert_eq!(rocky.rms_dex, 0.035);
    assert_eq!(icerock.rms_dex, 0.047);
    assert_eq!(
        (rocky.core_prefactor_rearth, rocky.core_exponent),
        CoreKindForFit::Rocky.radius_law()
    );
    assert_eq!(
        (icerock.core_prefactor_rearth, icerock.core_exponent),
        CoreKindForFit::IceRock.radius_law()
    );
    assert_eq!(
        (rocky.core_prefactor_rearth, rocky.core_exponent),
        (0.97, 0.28)
    );
    assert_eq!(
        (icerock.core_prefactor_rearth, icerock.core_exponent),
        (1.27, 0.27)
    );
}

/// At the pivot (1 M⊕, f_env = 0.05, 1 F⊕, 5 Gyr) every x_i = 0, so R_p = R_core + 10^c0
/// (CR16 Eq. 5); one more point checks the ordering of the quadratic terms by hand.
#[test]
fn design_row_order_and_pivot() {
    let (rocky, _) = paper_tables();
    let row = design_row(1.0, 0.05, 1.0, 5.0);
    assert_eq!(row[0], 1.0);
    assert!(row[1..].iter().all(|x| x.abs() < 1e-15), "{row:?}");
    let r = predict_radius_rearth(
        &rocky.coefficients,
        CoreKindForFit::Rocky,
        1.0,
        0.05,
        1.0,
        5.0,
    );
    let expected = 0.97 * 0.95f64.powf(0.28) + 10f64.powf(0.131);
    assert!((r - expected).abs() < 1e-12, "{r} vs {expected}");

    // x = (log10 10, log10(0.5/0.05), log10 100, log10(50/5)) = (1, 1, 2, 1).
    let row = design_row(10.0, 0.5, 100.0, 50.0);
    let expect = [1., 1., 1., 2., 1., 1., 2., 1., 2., 1., 2., 1., 1., 4., 1.];
    for (k, (a, b)) in row.iter().zip(expect.iter()).enumerate() {
        assert!(
            (a - b).abs() < 1e-12,
            "term {} = {a}, expected {b}",
            COEFFICIENT_NAMES[k]
        );
    }
}

/// Noise-free samples generated from the paper's rocky coefficients are recovered exactly.
#[test]
fn refit_recovers_paper_coefficients_without_noise() {
    let (rocky, _) = paper_tables();
    let samples = synthetic_samples(&rocky, 0.0, &mut Gauss::new(1));
    let res = fit(&samples).unwrap();
    assert_eq!(res.n_used, 1600);
    assert_eq!(res.n_dropped(), 0);
    let mut worst: f64 = 0.0;
    for k in 0..N_PARAMS {
        let d = (res.coefficients.values[k] - rocky.coefficients.values[k]).abs();
        worst = worst.max(d);
        assert!(
            d < 1e-8,
            "{}: {} vs {}",
            COEFFICIENT_NAMES[k],
            res.coefficients.values[k],
            rocky.coefficients.values[k]
        );
    }
    println!(
        "noise-free refit: max |Δc| = {worst:e}, rms = {:e} dex",
        res.rms_dex
    );
    assert!(res.rms_dex < 1e-10, "rms {}", res.rms_dex);
    assert!((res.adjusted_r_squared - 1.0).abs() < 1e-12);
    let cmp = compare(&res, &rocky);
    assert!(cmp
        .iter()
        .all(|c| c.within_3_sigma && c.delta_over_sigma.abs() < 1e-5));
}

/// With 0.035 dex Gaussian noise (the paper's rms) the fit returns rms ≈ 0.035 and every
/// coefficient within 4 of its standard errors of the truth.
#[test]
fn refit_with_paper_level_noise() {
    let (rocky, _) = paper_tables();
    let noise = 0.035;
    let samples = synthetic_samples(&rocky, noise, &mut Gauss::new(20_160_831));
    let res = fit(&samples).unwrap();
    println!(
        "noisy refit: rms = {:.5} dex, σ = {:.5} dex, R² = {:.5}, adj R² = {:.5}",
        res.rms_dex, res.residual_sigma_dex, res.r_squared, res.adjusted_r_squared
    );
    assert!(
        (res.rms_dex - noise).abs() < 0.1 * noise,
        "rms {} vs {noise}",
        res.rms_dex
    );
    for k in 0..N_PARAMS {
        let d = res.coefficients.values[k] - rocky.coefficients.values[k];
        let z = d / res.std_errors.values[k];
        println!(
            "  {:>5}: truth {:+.3}  fit {:+.5} ± {:.5}  z = {:+.2}",
            COEFFICIENT_NAMES[k],
            rocky.coefficients.values[k],
            res.coefficients.values[k],
            res.std_errors.values[k],
            z
        );
        assert!(z.abs() < 4.0, "{}: z = {z}", COEFFICIENT_NAMES[k]);
        assert!(res.std_errors.values[k] > 0.0);
    }
    assert!(res.adjusted_r_squared < 1.0 && res.adjusted_r_squared < res.r_squared);
    let md = comparison_markdown(&res, &rocky);
    println!("{md}");
    assert!(md.contains("| c_13 | -0.168 ± 0.002 |"), "{md}");
    assert!(md.contains("rms error"));
    assert!(md.contains("adjusted R²"));
}

/// Minimum envelope thickness R_p − R_core [R⊕] for a Table 2/3 cell to test Eq. (5).
///
/// CR16's R_core is only "≈ 0.97 M_core^0.28": Table 2 itself puts the 20 M⊕, f_env = 1e-4
/// planet at 2.23 R⊕, below the law's 2.244 R⊕, so the law is off by ≥ 0.014 R⊕ there. For an
/// envelope thinner than 0.1 R⊕ that alone is ≥ log10(1 + 0.014/0.1) = 0.057 dex, more than the
/// fit's quoted 0.035 dex rms: such cells test the core law, not Eq. (5). They are counted and
/// their residuals reported, but kept out of the asserted rms.
const MIN_ENVELOPE_REARTH: f64 = 0.1;

/// Residual statistics of Eq. (5) against a CR16 radius table at 10 F⊕, 10 Gyr.
struct TableCheck {
    n_cells: usize,
    n_below_core: usize,
    rms_all_dex: f64,
    n_thick: usize,
    rms_thick_dex: f64,
    mean_thick_dex: f64,
    worst_all: (f64, f64, f64),
    rel_rms: f64,
    rel_max: f64,
}

fn check_against_table(csv: &str, paper: &Table4) -> TableCheck {
    let core = paper.core;
    let text = std::fs::read_to_string(csv)
        .unwrap_or_else(|e| panic!("reference file missing: {csv}: {e}"));
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap().trim(),
        "flux_fearth,mass_mearth,f_env,radius_rearth"
    );
    let (mut all, mut thick, mut rel) = (Vec::new(), Vec::new(), Vec::new());
    let (mut n_cells, mut n_below_core) = (0, 0);
    let mut worst_all = (0.0_f64, 0.0, 0.0);
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|s| s.trim().parse().unwrap()).collect();
        let (flux, mass, f_env, r_paper) = (v[0], v[1], v[2], v[3]);
        if flux != 10.0
            || r_paper.is_nan()
            || !(1e-4..=0.2).contains(&f_env)
            || !(1.0..=20.0).contains(&mass)
        {
            continue;
        }
        n_cells += 1;
        let r_fit =
            predict_radius_checked(&paper.coefficients, core, mass, f_env, flux, 10.0).unwrap();
        rel.push(r_fit / r_paper - 1.0);
        let r_core = core.core_radius_rearth(mass, f_env);
        if r_paper <= r_core {
            n_below_core += 1;
            continue;
        }
        let d = (r_paper - r_core).log10() - (r_fit - r_core).log10();
        if d.abs() > worst_all.0.abs() {
            worst_all = (d, mass, f_env);
        }
        all.push(d);
        if r_paper - r_core >= MIN_ENVELOPE_REARTH {
            thick.push(d);
        }
    }
    let rms = |v: &[f64]| (v.iter().map(|d| d * d).sum::<f64>() / v.len() as f64).sqrt();
    TableCheck {
        n_cells,
        n_below_core,
        rms_all_dex: rms(&all),
        n_thick: thick.len(),
        rms_thick_dex: rms(&thick),
        mean_thick_dex: thick.iter().sum::<f64>() / thick.len() as f64,
        worst_all,
        rel_rms: rms(&rel),
        rel_max: rel.iter().fold(0.0_f64, |m, d| m.max(d.abs())),
    }
}

fn report(label: &str, c: &TableCheck) {
    println!(
        "{label} @ 10 F⊕, 10 Gyr: {} cells; {} with R_p ≤ R_core; all {} others: rms {:.4} dex, \
         worst {:+.3} dex at {} M⊕, f_env {}; {} with R_p − R_core ≥ {MIN_ENVELOPE_REARTH} R⊕: \
         rms {:.4} dex, mean {:+.4} dex; R_p relative error over all cells: rms {:.4}, max {:.4}",
        c.n_cells,
        c.n_below_core,
        c.n_cells - c.n_below_core,
        c.rms_all_dex,
        c.worst_all.0,
        c.worst_all.1,
        c.worst_all.2,
        c.n_thick,
        c.rms_thick_dex,
        c.mean_thick_dex,
        c.rel_rms,
        c.rel_max
    );
}

/// CR16 Eq. (5) with the rocky coefficients against CR16 Table 2 at 10 F⊕, 10 Gyr (the only
/// flux column of Table 2 inside 4–400 F⊕). The paper quotes 0.035 dex rms over its grid; we
/// require < 0.1 dex on the cells with an envelope ≥ 0.1 R⊕ (see [`MIN_ENVELOPE_REARTH`]).
/// The rms over all cells and the relative R_p errors are printed, not asserted.
#[test]
fn paper_fit_reproduces_paper_table2_at_10_fearth() {
    let (rocky, _) = paper_tables();
    let c = check_against_table(TABLE2_CSV, &rocky);
    report("CR16 Table 2 (rocky)", &c);
    // 99 cells at 10 F⊕ in 1–20 M⊕, 1e-4 ≤ f_env ≤ 0.2, of which 9 are blank in the paper.
    assert_eq!(c.n_cells, 90);
    assert!(c.n_thick >= 75, "{} thick-envelope cells", c.n_thick);
    assert!(c.rms_thick_dex < 0.1, "rms {} dex", c.rms_thick_dex);
}

/// The same for the ice–rock coefficients against CR16 Table 3 at 10 F⊕, 10 Gyr (paper's
/// rms 0.047 dex).
#[test]
fn paper_fit_reproduces_paper_table3_at_10_fearth() {
    let (_, icerock) = paper_tables();
    let c = check_against_table(TABLE3_CSV, &icerock);
    report("CR16 Table 3 (ice-rock)", &c);
    assert!(c.n_cells >= 80, "{} cells", c.n_cells);
    assert!(c.n_thick >= 75, "{} thick-envelope cells", c.n_thick);
    assert!(c.rms_thick_dex < 0.1, "rms {} dex", c.rms_thick_dex);
}

#[test]
fn drops_out_of_range_and_sub_core_samples() {
    let (rocky, _) = paper_tables();
    let mut samples = synthetic_samples(&rocky, 0.0, &mut Gauss::new(3));
    let base = samples[0];
    samples.push(FitSample {
        flux_fearth: 1000.0,
        ..base
    });
    samples.push(FitSample {
        mass_mearth: 0.5,
        ..base
    });
    samples.push(FitSample { f_env: 0.5, ..base });
    samples.push(FitSample {
        age_gyr: 0.01,
        ..base
    });
    // R_p = R_core exactly, and below it.
    let r_core = CoreKindForFit::Rocky.core_radius_rearth(base.mass_mearth, base.f_env);
    samples.push(FitSample {
        radius_rearth: r_core,
        ..base
    });
    samples.push(FitSample {
        radius_rearth: 0.5 * r_core,
        ..base
    });
    let res = fit(&samples).unwrap();
    assert_eq!(res.n_used, 1600);
    assert_eq!(res.n_dropped_out_of_range, 4);
    assert_eq!(res.n_dropped_below_core, 2);
    assert_eq!(res.n_dropped(), 6);
    assert!(matches!(
        predict_radius_checked(
            &rocky.coefficients,
            CoreKindForFit::Rocky,
            1.0,
            0.01,
            1000.0,
            10.0
        ),
        Err(FitError::OutOfRange {
            argument: "flux_fearth",
            ..
        })
    ));
}

#[test]
fn compare_reports_combined_sigma() {
    let (rocky, icerock) = paper_tables();
    let res = fit(&synthetic_samples(&rocky, 0.0, &mut Gauss::new(5))).unwrap();
    // Our noise-free errors are ~0, so Δ/σ ≈ (rocky − icerock)/σ_icerock; c_13: (−0.168 + 0.210)/0.003 = 14.
    let cmp = compare(&res, &icerock);
    let c13 = cmp.iter().find(|c| c.name == "c_13").unwrap();
    assert!(
        (c13.delta_over_sigma - 14.0).abs() < 1e-6,
        "{}",
        c13.delta_over_sigma
    );
    assert!(!c13.within_3_sigma);
    // c_34 is 0.031 ± 0.002 in both columns.
    let c34 = cmp.iter().find(|c| c.name == "c_34").unwrap();
    assert!(c34.delta_over_sigma.abs() < 1e-6 && c34.within_3_sigma);
}

#[test]
fn too_few_samples_is_an_error() {
    let (rocky, _) = paper_tables();
    let samples: Vec<_> = synthetic_samples(&rocky, 0.0, &mut Gauss::new(7))
        .into_iter()
        .step_by(107)
        .take(N_PARAMS)
        .collect();
    match fit(&samples) {
        Err(FitError::TooFewSamples {
            n_used: 15,
            n_params: 15,
            ..
        }) => {}
        other => panic!("expected TooFewSamples, got {other:?}"),
    }
    assert!(matches!(
        fit(&[]),
        Err(FitError::TooFewSamples { n_used: 0, .. })
    ));
}

#[test]
fn single_age_is_singular() {
    let (rocky, _) = paper_tables();
    let samples: Vec<_> = synthetic_samples(&rocky, 0.0, &mut Gauss::new(9))
        .into_iter()
        .filter(|s| s.age_gyr == 1.0)
        .collect();
    match fit(&samples) {
        Err(FitError::Singular {
            column: 4,
            name: "c_4",
            ..
        }) => {}
        other => panic!("expected Singular at c_4, got {other:?}"),
    }
}

#[test]
fn nan_sample_is_an_error() {
    let (rocky, _) = paper_tables();
    let mut samples = synthetic_samples(&rocky, 0.0, &mut Gauss::new(11));
    samples[17].radius_rearth = f64::NAN;
    match fit(&samples) {
        Err(FitError::NonFiniteSample {
            index: 17,
            field: "radius_rearth",
            ..
        }) => {}
        other => panic!("expected NonFiniteSample, got {other:?}"),
    }
    samples[17].radius_rearth = 2.0;
    samples[3].flux_fearth = f64::INFINITY;
    assert!(matches!(
        fit(&samples),
        Err(FitError::NonFiniteSample {
            index: 3,
            field: "flux_fearth",
            ..
        })
    ));
}

#[test]
fn mixed_core_kinds_is_an_error() {
    let (rocky, _) = paper_tables();
    let mut samples = synthetic_samples(&rocky, 0.0, &mut Gauss::new(13));
    samples[40].core = CoreKindForFit::IceRock;
    assert!(matches!(
        fit(&samples),
        Err(FitError::MixedCoreKinds { index: 40, .. })
    ));
}

#[test]
fn malformed_csv_is_an_error_naming_the_line() {
    let good = std::fs::read_to_string(TABLE4_CSV).unwrap();
    let src = Path::new("test.csv");
    assert!(parse_table4(&good, src).is_ok());

    // A non-number on line 4 (c_2 rocky).
    let bad = good.replace("c_2,0.631", "c_2,0.6x1");
    match parse_table4(&bad, src) {
        Err(FitError::Parse {
            line: 4,
            ref reason,
            ..
        }) if reason.contains("c_2") => {}
        other => panic!("expected Parse at line 4, got {other:?}"),
    }
    // Wrong field count on line 3.
    let bad = good.replace("c_1,-0.348,0.008,", "c_1,-0.348,");
    assert!(matches!(
        parse_table4(&bad, src),
        Err(FitError::Parse { line: 3, .. })
    ));
    // Wrong header.
    let bad = good.replacen("rocky_err", "rocky_sigma", 1);
    assert!(matches!(
        parse_table4(&bad, src),
        Err(FitError::Parse { line: 1, .. })
    ));
    // Missing row.
    let bad: String = good
        .lines()
        .filter(|l| !l.starts_with("c_44,"))
        .map(|l| format!("{l}\n"))
        .collect();
    match parse_table4(&bad, src) {
        Err(FitError::MissingRow { ref row, .. }) if row == "c_44" => {}
        other => panic!("expected MissingRow c_44, got {other:?}"),
    }
    // Duplicated row.
    let bad = format!("{good}c_0,0.1,0.1,0.1,0.1\n");
    assert!(matches!(
        parse_table4(&bad, src),
        Err(FitError::Parse { .. })
    ));
    // Empty text.
    assert!(matches!(
        parse_table4("", src),
        Err(FitError::Parse { line: 1, .. })
    ));
    // Missing file.
    let err = read_table4(Path::new("/nonexistent/table4.csv")).unwrap_err();
    assert!(matches!(err, FitError::Io { .. }));
    assert!(err.to_string().contains("/nonexistent/table4.csv"));
}
