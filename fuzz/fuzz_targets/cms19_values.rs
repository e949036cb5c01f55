//! The CMS19/CD21 table reader (`kelvin_eos::cms19::Cms19Grid::parse`) on well-formed tables
//! with arbitrary values, and the EOS built from them (`kelvin_eos::cms19::Cms19`).
//!
//! Input: structured bytes that choose a rectangular sub-grid of the published grid (up to
//! 8 × 24 nodes; 1 input in 256 the whole 121 × 441 grid), fill it with smooth ideal-gas-like values, then edit it:
//! entries set to arbitrary numbers (NaN, ±inf, huge, tiny, negative, …), isotherm headers in
//! the other published spelling, whole lines replaced by arbitrary text. Checks that nothing
//! panics; that a table whose lines were not replaced parses whenever it is at least 2 × 2,
//! with the ranges and nodes of the sub-grid chosen; that the interpolated ln ρ and partials
//! are finite wherever a point is returned; and that the `"cms19"` EOS read from the table
//! (as H and as He, checksums off) returns at arbitrary and in-range points either a state
//! whose every field is finite or a typed error.
#![no_main]

use kelvin_eos::cms19::{
    Cms19, Cms19Grid, Cms19Options, Cms19Table, D_LOG10_P, D_LOG10_T, LOG10_P_GPA_MIN, LOG10_T_MIN,
    N_COLUMNS, N_P, N_T,
};
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::sync::OnceLock;

/// Build and evaluate the EOS for tables up to this many nodes (file writes per input).
const MAX_EOS_NODES: usize = 4096;

fn log10_t(i: usize) -> f64 {
    LOG10_T_MIN + D_LOG10_T * i as f64
}

fn log10_p_gpa(j: usize) -> f64 {
    LOG10_P_GPA_MIN + D_LOG10_P * j as f64
}

/// The synthetic row of published node (i, j).
fn base_row(i: usize, j: usize) -> [f64; N_COLUMNS] {
    let (lt, lp) = (log10_t(i), log10_p_gpa(j));
    [
        lt,
        lp,
        lp - lt + 2.44,
        0.5 * lt - 1.9,
        0.3 * lt - 0.05 * lp - 1.0,
        -1.0,
        1.0,
        0.3,
        -0.05,
        0.3,
    ]
}

fn format_row(r: &[f64; N_COLUMNS]) -> String {
    let mut s = String::with_capacity(16 * N_COLUMNS);
    for v in r {
        let _ = write!(s, " {v:15.6E}");
    }
    s
}

/// The formatted synthetic rows of every published node, isotherm-major (built once: float
/// formatting dominates the cost of an input otherwise).
fn base_rows() -> &'static [String] {
    static R: OnceLock<Vec<String>> = OnceLock::new();
    R.get_or_init(|| {
        (0..N_T)
            .flat_map(|i| (0..N_P).map(move |j| format_row(&base_row(i, j))))
            .collect()
    })
}

fn header(i: usize, alt: bool) -> String {
    if alt {
        format!("#iT= {} log T= {:.3}", i + 1, log10_t(i))
    } else {
        format!("# I= {:2} log T= {:.3}", i + 1, log10_t(i))
    }
}

fn special(u: &mut Unstructured) -> Result<f64> {
    Ok(match u.int_in_range(0..=11)? {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => f64::MAX,
        4 => -f64::MAX,
        5 => 0.0,
        6 => -9.0,
        7 => f64::MIN_POSITIVE,
        8 => 1e-300,
        9 => 400.0,
        _ => u.arbitrary::<f64>()?,
    })
}

/// A sub-grid: first published isotherm and pressure, and their counts.
#[derive(Debug, Clone, Copy)]
struct Sub {
    i0: usize,
    nt: usize,
    j0: usize,
    np: usize,
}

impl Sub {
    fn n_lines(&self) -> usize {
        1 + self.nt * (self.np + 1)
    }
    /// Line index of the header of isotherm `i` (published index).
    fn header_line(&self, i: usize) -> usize {
        1 + (i - self.i0) * (self.np + 1)
    }
    /// Line index of row (i, j) (published indices).
    fn row_line(&self, i: usize, j: usize) -> usize {
        self.header_line(i) + 1 + (j - self.j0)
    }
}

struct Case {
    sub: Sub,
    /// Replaced lines: line index → text.
    lines: BTreeMap<usize, String>,
    /// Whether a line was replaced by arbitrary text or a grid coordinate changed.
    broken: bool,
    /// Points (ln P [dyn cm⁻²], ln T [K]) to evaluate.
    points: Vec<(f64, f64)>,
}

fn case(u: &mut Unstructured) -> Result<Case> {
    let sub = if u.ratio(1, 256)? {
        Sub {
            i0: 0,
            nt: N_T,
            j0: 0,
            np: N_P,
        }
    } else {
        let i0 = u.int_in_range(0..=N_T - 1)?;
        let j0 = u.int_in_range(0..=N_P - 1)?;
        Sub {
            i0,
            nt: u.int_in_range(1..=(N_T - i0).min(8))?,
            j0,
            np: u.int_in_range(1..=(N_P - j0).min(24))?,
        }
    };
    let mut lines = BTreeMap::new();
    let mut broken = false;
    for _ in 0..u.int_in_range(0..=32)? {
        match u.int_in_range(0..=15)? {
            // One entry of one row.
            0..=11 => {
                let i = u.int_in_range(sub.i0..=sub.i0 + sub.nt - 1)?;
                let j = u.int_in_range(sub.j0..=sub.j0 + sub.np - 1)?;
                let mut r = base_row(i, j);
                r[u.int_in_range(2..=N_COLUMNS - 1)?] = special(u)?;
                if u.ratio(1, 16)? {
                    r[u.int_in_range(0..=1)?] = special(u)?;
                    broken = true;
                }
                lines.insert(sub.row_line(i, j), format_row(&r));
            }
            // An isotherm header in the other spelling.
            12 | 13 => {
                let i = u.int_in_range(sub.i0..=sub.i0 + sub.nt - 1)?;
                lines.insert(sub.header_line(i), header(i, true));
            }
            // Any line replaced by arbitrary text.
            _ => {
                let k = u.int_in_range(0..=sub.n_lines() - 1)?;
                let s: &str = u.arbitrary()?;
                lines.insert(k, s.to_string());
                broken = true;
            }
        }
    }
    let ln10 = std::f64::consts::LN_10;
    let (lt0, lt1) = (log10_t(sub.i0), log10_t(sub.i0 + sub.nt - 1));
    let (lp0, lp1) = (
        log10_p_gpa(sub.j0) + 10.0,
        log10_p_gpa(sub.j0 + sub.np - 1) + 10.0,
    );
    let mut points = Vec::new();
    for _ in 0..u.int_in_range(1..=12)? {
        if u.ratio(1, 4)? {
            points.push((u.arbitrary()?, u.arbitrary()?));
        } else {
            let fp = f64::from(u.int_in_range(0..=1_000_000u32)?) / 1e6;
            let ft = f64::from(u.int_in_range(0..=1_000_000u32)?) / 1e6;
            points.push((
                (lp0 + fp * (lp1 - lp0)) * ln10,
                (lt0 + ft * (lt1 - lt0)) * ln10,
            ));
        }
    }
    Ok(Case {
        sub,
        lines,
        broken,
        points,
    })
}

fn text_of(c: &Case) -> String {
    let s = c.sub;
    let mut text = String::with_capacity(170 * s.n_lines());
    let mut push = |k: usize, line: &str| {
        text.push_str(c.lines.get(&k).map_or(line, String::as_str));
        text.push('\n');
    };
    push(
        0,
        "#log T [K]  log P [GPa]  log rho  log U  log S  dlrho/dlT_P  dlrho/dlP_T  dlS/dlT_P  \
         dlS/dlP_T  grad_ad",
    );
    let rows = base_rows();
    for i in s.i0..s.i0 + s.nt {
        push(s.header_line(i), &header(i, false));
        for j in s.j0..s.j0 + s.np {
            push(s.row_line(i, j), &rows[i * N_P + j]);
        }
    }
    text
}

fn check_grid(c: &Case, g: &Cms19Grid) {
    let s = c.sub;
    assert!(g.n_masked() <= s.nt * s.np);
    if !c.broken {
        let (t0, t1) = g.log10_t_range();
        let (p0, p1) = g.log10_p_gpa_range();
        assert!((t0 - log10_t(s.i0)).abs() < 1e-9 && (t1 - log10_t(s.i0 + s.nt - 1)).abs() < 1e-9);
        assert!(
            (p0 - log10_p_gpa(s.j0)).abs() < 1e-9
                && (p1 - log10_p_gpa(s.j0 + s.np - 1)).abs() < 1e-9
        );
        assert_eq!(g.is_full_grid(), (s.nt, s.np) == (N_T, N_P));
        for (i, j) in [
            (s.i0, s.j0),
            (s.i0 + s.nt - 1, s.j0 + s.np - 1),
            (s.i0 + s.nt, s.j0),
            (s.i0, s.j0 + s.np),
        ] {
            let inside = i < s.i0 + s.nt && j < s.j0 + s.np;
            assert_eq!(g.raw_row(i, j).is_some(), inside, "raw_row({i}, {j})");
        }
    }
    for &(ln_p, ln_t) in &c.points {
        if let Some(p) = g.point(ln_p, ln_t) {
            let d = p.ln_rho;
            assert!(
                d.val.is_finite() && d.d_ln_p.is_finite() && d.d_ln_t.is_finite(),
                "non-finite ln rho at ln P = {ln_p}, ln T = {ln_t}: {p:?}"
            );
            assert!(!p.s.val.is_nan() && !p.u.val.is_nan(), "NaN s or u: {p:?}");
        }
    }
}

fn check_eos(c: &Case, text: &str) {
    let dir = kelvin_fuzz::scratch_dir().join("cms19");
    if let Err(e) = std::fs::create_dir_all(&dir) {
        panic!("fuzz harness: {e}");
    }
    for f in Cms19Table::Ivl.files() {
        kelvin_fuzz::write_file(&dir.join(f.file_name()), text.as_bytes());
    }
    let opts = Cms19Options {
        verify_checksums: false,
        ..Cms19Options::default()
    };
    let eos = match Cms19::from_dir_with(&dir, Cms19Table::Ivl, opts) {
        Ok(e) => e,
        Err(e) => panic!("a table that parses does not load as the cms19 EOS: {e}"),
    };
    for &(ln_p, ln_t) in &c.points {
        for y in [0.0, 0.275, 1.0] {
            match eos.eval_pt_y(y, ln_p, ln_t) {
                Ok(s) => {
                    let all = [
                        s.ln_rho.val,
                        s.ln_rho.d_ln_p,
                        s.ln_rho.d_ln_t,
                        s.s.val,
                        s.s.d_ln_p,
                        s.s.d_ln_t,
                        s.u.val,
                        s.u.d_ln_p,
                        s.u.d_ln_t,
                        s.grad_ad.val,
                        s.grad_ad.d_ln_p,
                        s.grad_ad.d_ln_t,
                        s.chi_rho,
                        s.chi_t,
                        s.cp,
                        s.cv,
                        s.gamma1,
                        s.mu,
                    ];
                    assert!(
                        all.iter().all(|v| v.is_finite()),
                        "non-finite EOS state at Y = {y}, ln P = {ln_p}, ln T = {ln_t}: {s:?}"
                    );
                }
                Err(e) => {
                    let _ = e.to_string();
                }
            }
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok(c) = case(&mut u) else {
        return;
    };
    let text = text_of(&c);
    if std::env::var_os("KELVIN_FUZZ_DEBUG").is_some() {
        eprintln!(
            "{:?}, {} edited lines, broken: {}",
            c.sub,
            c.lines.len(),
            c.broken
        );
    }
    let g = match Cms19Grid::parse("fuzz", &text) {
        Ok(g) => g,
        Err(e) => {
            let s = c.sub;
            assert!(
                c.broken || s.nt < 2 || s.np < 2,
                "a well-formed {} x {} table at ({}, {}) is refused: {e}",
                s.nt,
                s.np,
                s.i0,
                s.j0
            );
            return;
        }
    };
    check_grid(&c, &g);
    if c.sub.nt * c.sub.np <= MAX_EOS_NODES {
        check_eos(&c, &text);
    }
});
