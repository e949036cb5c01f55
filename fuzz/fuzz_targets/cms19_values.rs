//! The CMS19/CD21 table reader (`kelvin_eos::cms19::Cms19Grid::parse`) on complete tables.
//!
//! Input: structured bytes that edit a complete synthetic table (121 isotherms × 441 rows,
//! smooth ideal-gas-like values on the published grid): entries replaced by arbitrary numbers
//! (NaN, ±inf, huge, negative, …), whole lines replaced by arbitrary text, isotherm headers
//! in either published spelling. Then the table is parsed, its nodes and masks read and the
//! interpolants evaluated at arbitrary and in-range points. Checks that nothing panics and
//! that the interpolated ln ρ and its partials are finite wherever a point is returned (s and u
//! are exponentials of the interpolants and may overflow for absurd entries; the EOS checks
//! its results before returning them).
#![no_main]

use kelvin_eos::cms19::{
    Cms19Grid, D_LOG10_P, D_LOG10_T, LOG10_P_GPA_MIN, LOG10_T_MIN, N_COLUMNS, N_P, N_T,
};
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::sync::OnceLock;

/// The synthetic base row of node (i, j).
fn base_row(i: usize, j: usize) -> [f64; N_COLUMNS] {
    let lt = LOG10_T_MIN + D_LOG10_T * i as f64;
    let lp = LOG10_P_GPA_MIN + D_LOG10_P * j as f64;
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

/// The lines of the base table (one column-header line, then per isotherm a header and 441
/// rows), built once.
fn base_lines() -> &'static Vec<String> {
    static L: OnceLock<Vec<String>> = OnceLock::new();
    L.get_or_init(|| {
        let mut v = Vec::with_capacity(1 + N_T * (N_P + 1));
        v.push("#log T [K]  log P [GPa]  log rho  log U  log S  dlrho/dlT_P  dlrho/dlP_T  dlS/dlT_P  dlS/dlP_T  grad_ad".into());
        for i in 0..N_T {
            v.push(header(i, false));
            for j in 0..N_P {
                v.push(format_row(&base_row(i, j)));
            }
        }
        v
    })
}

fn header(i: usize, alt: bool) -> String {
    let lt = LOG10_T_MIN + D_LOG10_T * i as f64;
    if alt {
        format!("#iT= {} log T= {lt:.3}", i + 1)
    } else {
        format!("# I= {:2} log T= {lt:.3}", i + 1)
    }
}

fn line_of(i: usize, j: usize) -> usize {
    1 + i * (N_P + 1) + 1 + j
}

fn special(u: &mut Unstructured) -> Result<f64> {
    Ok(match u.int_in_range(0..=9)? {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => f64::MAX,
        4 => -f64::MAX,
        5 => 0.0,
        6 => -9.0,
        7 => f64::MIN_POSITIVE,
        _ => u.arbitrary::<f64>()?,
    })
}

struct Case {
    /// Replaced lines: line index → text.
    lines: BTreeMap<usize, String>,
    /// Points (ln P [dyn cm⁻²], ln T [K]) to evaluate.
    points: Vec<(f64, f64)>,
    /// Nodes to inspect.
    nodes: Vec<(usize, usize)>,
}

fn case(u: &mut Unstructured) -> Result<Case> {
    let mut lines = BTreeMap::new();
    let mut nodes = Vec::new();
    let n_lines = base_lines().len();
    for _ in 0..u.int_in_range(0..=48)? {
        match u.int_in_range(0..=9)? {
            // One entry of one row.
            0..=6 => {
                let i = u.int_in_range(0..=N_T - 1)?;
                let j = u.int_in_range(0..=N_P - 1)?;
                let mut r = base_row(i, j);
                let c = u.int_in_range(2..=N_COLUMNS - 1)?;
                r[c] = special(u)?;
                if u.ratio(1, 8)? {
                    r[u.int_in_range(0..=1)?] = special(u)?;
                }
                lines.insert(line_of(i, j), format_row(&r));
                nodes.push((i, j));
            }
            // An isotherm header in the other spelling.
            7 => {
                let i = u.int_in_range(0..=N_T - 1)?;
                lines.insert(line_of(i, 0) - 1, header(i, true));
            }
            // Any line replaced by arbitrary text.
            _ => {
                let k = u.int_in_range(0..=n_lines - 1)?;
                let s: &str = u.arbitrary()?;
                lines.insert(k, s.to_string());
            }
        }
    }
    let (lt0, lt1) = (LOG10_T_MIN, LOG10_T_MIN + D_LOG10_T * (N_T - 1) as f64);
    let (lp0, lp1) = (
        LOG10_P_GPA_MIN + 10.0,
        LOG10_P_GPA_MIN + 10.0 + D_LOG10_P * (N_P - 1) as f64,
    );
    let ln10 = std::f64::consts::LN_10;
    let mut points = Vec::new();
    for _ in 0..u.int_in_range(1..=16)? {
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
    for _ in 0..u.int_in_range(0..=8)? {
        nodes.push((u.int_in_range(0..=N_T)?, u.int_in_range(0..=N_P)?));
    }
    Ok(Case {
        lines,
        points,
        nodes,
    })
}

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok(c) = case(&mut u) else {
        return;
    };
    let base = base_lines();
    let mut text = String::with_capacity(170 * base.len());
    for (k, l) in base.iter().enumerate() {
        text.push_str(c.lines.get(&k).unwrap_or(l));
        text.push('\n');
    }
    let g = match Cms19Grid::parse("fuzz", &text) {
        Ok(g) => g,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    assert!(g.n_masked() <= N_T * N_P);
    for &(i, j) in &c.nodes {
        let inside = i < N_T && j < N_P;
        assert_eq!(g.raw_row(i, j).is_some(), inside);
        let _ = g.is_masked(i, j);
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
});
