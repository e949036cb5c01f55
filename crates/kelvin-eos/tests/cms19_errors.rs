//! Bad input to the CMS19 / CD21 reader: typed errors naming the file, line, path or
//! environment variable. The text worked on is the cool slice of the published hydrogen table
//! (`tests/data/cms19_slice/`, a 13 × 25 block of the published grid, checked against its
//! SHA-256); the published full files are exercised by `cms19_tables.rs` when `KELVIN_DATA`
//! names them. Only `environment_variable_is_named_in_errors_and_accepts_a_parent_directory`
//! touches `KELVIN_DATA` in this binary.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod cms19_support;

use std::f64::consts::LN_10;
use std::path::{Path, PathBuf};

use cms19_support::{load_slice, slice_options, slice_path, slice_text, Slice};
use kelvin_api::{Composition, Eos, EosError};
use kelvin_eos::cms19::{
    Cms19, Cms19Error, Cms19File, Cms19Grid, Cms19Options, Cms19Table, KELVIN_DATA_ENV,
};

/// The cool slice of TABLE_H_TP_v1: line 1 the column header, then 13 isotherms (log T 2.20 …
/// 2.80) of a header line and 25 rows (log P −4.20 … −3.00 GPa) each; isotherm k starts at
/// line 2 + 26 (k − 1).
fn h_text() -> String {
    slice_text(Slice::Cool, Cms19File::H)
}

/// Whether two (min, max) ranges agree to round-off.
fn close(a: (f64, f64), b: (f64, f64)) -> bool {
    (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9
}

/// A fresh, empty scratch directory under the system temp dir.
fn scratch_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("kelvin_cms19_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_slice_parses_as_a_sub_grid() {
    let g = Cms19Grid::parse("TABLE_H_TP_v1", &h_text()).unwrap();
    // First data row of the slice (line 3): log T = 2.2, log P = -4.2, log rho = -4.01553, at
    // published indices (4, 96).
    let r = g.raw_row(4, 96).unwrap();
    assert_eq!((r[0], r[1], r[2]), (2.2, -4.2, -4.01553));
    // Last row: log T = 2.8, log P = -3.0 (indices (16, 120)).
    let r = g.raw_row(16, 120).unwrap();
    assert_eq!((r[0], r[1]), (2.8, -3.0));
    // Outside the block: none.
    for (i, j) in [(0, 0), (3, 96), (17, 96), (4, 95), (4, 121), (121, 0)] {
        assert!(g.raw_row(i, j).is_none(), "({i}, {j})");
        assert!(!g.is_masked(i, j));
    }
    assert!(close(g.log10_t_range(), (2.2, 2.8)));
    assert!(close(g.log10_p_gpa_range(), (-4.2, -3.0)));
    assert!(!g.is_full_grid());
    // The molecular gas at 1-10 bar is physical everywhere: nothing masked.
    assert_eq!(g.n_masked(), 0);
    // The hot slice (10^7 K) goes below log rho = -8 (README_DirEOS2019 warning): masked.
    let hot = Cms19Grid::parse("hot", &slice_text(Slice::Hot, Cms19File::H)).unwrap();
    let r = hot.raw_row(100, 110).unwrap();
    assert_eq!((r[0], r[1]), (7.0, -3.5));
    assert!(r[2] < -8.0 && hot.is_masked(100, 110));
    let r = hot.raw_row(100, 140).unwrap();
    assert!(r[2] > -8.0 && !hot.is_masked(100, 140));
}

#[test]
fn truncated_file_is_a_parse_error_at_its_last_line() {
    let text = h_text();
    let lines: Vec<&str> = text.lines().collect();
    // Line 200 is the 16th row of isotherm 8 (header at line 184).
    let cut = lines[..200].join("\n");
    match Cms19Grid::parse("cut", &cut) {
        Err(Cms19Error::Parse { file, line, reason }) => {
            assert_eq!(file, "cut");
            assert_eq!(line, 200);
            assert!(reason.contains("truncated"), "{reason}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    // A row cut in the middle: wrong number of columns, at that line (a row of isotherm 2).
    let mut partial: Vec<String> = lines[..50].iter().map(|s| s.to_string()).collect();
    let last = partial.last_mut().unwrap();
    last.truncate(40);
    match Cms19Grid::parse("partial", &partial.join("\n")) {
        Err(Cms19Error::Parse { line, reason, .. }) => {
            assert_eq!(line, 50);
            assert!(reason.contains("expected 10"), "{reason}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    assert!(matches!(
        Cms19Grid::parse("empty", ""),
        Err(Cms19Error::Parse { line: 0, .. })
    ));
    // Cut just after a complete isotherm, the text is a smaller sub-grid in its own right:
    // only the published checksums tell (see `corrupted_or_truncated_file_in_a_directory`).
    let seven = Cms19Grid::parse("seven", &lines[..183].join("\n")).unwrap();
    assert!(close(seven.log10_t_range(), (2.2, 2.5)));
    // One isotherm, or one row per isotherm, cannot be interpolated.
    for (what, text) in [
        ("one isotherm", lines[..27].join("\n")),
        (
            "one row each",
            lines
                .iter()
                .enumerate()
                .filter(|(k, _)| *k < 3 || (*k - 1) % 26 < 2)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n"),
        ),
    ] {
        match Cms19Grid::parse(what, &text) {
            Err(Cms19Error::Parse { reason, .. }) => {
                assert!(reason.contains("at least 2"), "{what}: {reason}")
            }
            other => panic!("{what}: expected a parse error, got {other:?}"),
        }
    }
}

#[test]
fn garbage_number_is_a_parse_error_naming_line_and_column() {
    let text = h_text();
    let mut lines: Vec<String> = text.lines().map(|s| s.to_string()).collect();
    // Line 100 (1-based) is a data row; corrupt its third number.
    assert!(!lines[99].trim_start().starts_with('#'));
    let toks: Vec<String> = lines[99].split_whitespace().map(String::from).collect();
    lines[99] = lines[99].replacen(&toks[2], "0.12x456E+01", 1);
    match Cms19Grid::parse("garbage", &lines.join("\n")) {
        Err(Cms19Error::Parse { line, reason, .. }) => {
            assert_eq!(line, 100);
            assert!(
                reason.contains("column 3") && reason.contains("0.12x456E+01"),
                "{reason}"
            );
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    // A row off the grid (log P changed) is refused too.
    let mut lines2: Vec<String> = text.lines().map(|s| s.to_string()).collect();
    lines2[99] = lines2[99].replacen(&toks[1], "0.555555E+01", 1);
    assert!(matches!(
        Cms19Grid::parse("offgrid", &lines2.join("\n")),
        Err(Cms19Error::Parse { line: 100, .. })
    ));
}

/// A sub-grid must be a rectangular block of the published grid: consecutive published
/// isotherms, each with the same run of published pressures.
#[test]
fn a_sub_grid_that_is_not_a_block_of_the_published_grid_is_a_parse_error() {
    let text = h_text();
    let lines: Vec<String> = text.lines().map(|s| s.to_string()).collect();
    let parse = |ls: &[String]| Cms19Grid::parse("sub", &ls.join("\n"));
    let expect = |r: Result<Cms19Grid, Cms19Error>, line_want: usize, part: &str| match r {
        Err(Cms19Error::Parse { line, reason, .. }) => {
            assert_eq!(line, line_want, "{reason}");
            assert!(reason.contains(part), "{reason}");
        }
        other => panic!("expected a parse error with {part:?}, got {other:?}"),
    };
    // A row missing inside isotherm 3 (line 60): the next row is off the grid.
    let mut a = lines.clone();
    a.remove(59);
    expect(parse(&a), 60, "off the grid");
    // Its last row missing (line 79): reported at the next isotherm's header (line 80, now 79).
    let mut a = lines.clone();
    a.remove(78);
    expect(parse(&a), 79, "has 24 rows, expected 25");
    // Isotherm 5 (lines 106-131) left out: the next header is not the next isotherm.
    let mut b = lines.clone();
    b.drain(105..131);
    expect(parse(&b), 106, "expected 2.40");
    // A first isotherm between two published ones.
    let mut c = lines.clone();
    c[1] = c[1].replace("2.200", "2.225");
    expect(parse(&c), 2, "not an isotherm of the published grid");
    // The second isotherm starting one pressure later than the first (its first row gone).
    let mut d = lines.clone();
    d.remove(28);
    expect(parse(&d), 29, "off the grid");
    // A first pressure between two published ones.
    let mut e = lines.clone();
    e[2] = e[2].replacen("-0.420000E+01", "-0.421000E+01", 1);
    expect(parse(&e), 3, "not a pressure of the published grid");
}

#[test]
fn missing_directory_and_file_are_typed_errors() {
    let nowhere = Path::new("/nonexistent/kelvin/cms19");
    match Cms19::from_dir(nowhere, Cms19Table::Ivl) {
        Err(e @ Cms19Error::MissingDir { .. }) => {
            assert!(e.to_string().contains("/nonexistent/kelvin/cms19"), "{e}");
        }
        other => panic!("expected MissingDir, got {other:?}"),
    }
    let empty = scratch_dir("empty");
    match Cms19::from_dir(&empty, Cms19Table::Cd21) {
        Err(Cms19Error::MissingFile { path, env_var }) => {
            assert_eq!(path, empty.join("TABLEEOS_2021_TP_Y0275_v1"));
            assert_eq!(env_var, None);
        }
        other => panic!("expected MissingFile, got {other:?}"),
    }
    // The dense slice has no CD21 files.
    match Cms19::from_dir_with(Slice::Dense.dir(), Cms19Table::Cd21, slice_options()) {
        Err(Cms19Error::MissingFile { path, .. }) => {
            assert!(
                path.ends_with("dense/TABLEEOS_2021_TP_Y0275_v1"),
                "{path:?}"
            )
        }
        other => panic!("expected MissingFile, got {other:?}"),
    }
    // Converted to the shared EOS error, the path is kept.
    let e: EosError = Cms19::from_dir(nowhere, Cms19Table::Ivl)
        .unwrap_err()
        .into();
    assert!(matches!(e, EosError::Table { ref table, .. } if table.contains("nonexistent")));
    std::fs::remove_dir_all(&empty).unwrap();
}

#[test]
fn environment_variable_is_named_in_errors_and_accepts_a_parent_directory() {
    // The only test in this binary that touches KELVIN_DATA.
    std::env::remove_var(KELVIN_DATA_ENV);
    assert_eq!(
        Cms19::from_env(Cms19Table::Ivl).unwrap_err(),
        Cms19Error::EnvNotSet {
            var: KELVIN_DATA_ENV
        }
    );
    std::env::set_var(KELVIN_DATA_ENV, "/nonexistent/kelvin_data");
    let e = Cms19::from_env(Cms19Table::Ivl).unwrap_err();
    assert!(matches!(
        e,
        Cms19Error::MissingDir {
            env_var: Some("KELVIN_DATA"),
            ..
        }
    ));
    assert!(e.to_string().contains("KELVIN_DATA"), "{e}");
    // A directory holding a cms19/ folder with the tables is accepted as the data directory.
    let parent = scratch_dir("parent");
    let sub = parent.join("cms19");
    std::fs::create_dir(&sub).unwrap();
    for f in [Cms19File::H, Cms19File::He] {
        std::fs::copy(slice_path(Slice::Cool, f), sub.join(f.file_name())).unwrap();
    }
    std::env::set_var(KELVIN_DATA_ENV, &parent);
    let eos = Cms19::from_env_with(Cms19Table::Ivl, slice_options()).unwrap();
    assert_eq!(eos.checksums()[0].path, sub.join("TABLE_H_TP_v1"));
    // With verification (the default) a slice is refused: it is not the published file.
    match Cms19::from_env(Cms19Table::Ivl) {
        Err(Cms19Error::Size { path, expected, .. }) => {
            assert_eq!((path, expected), (sub.join("TABLE_H_TP_v1"), 8_060_201));
        }
        other => panic!("expected a size error, got {other:?}"),
    }
    std::env::remove_var(KELVIN_DATA_ENV);
    std::fs::remove_dir_all(&parent).unwrap();
}

#[test]
fn corrupted_or_truncated_file_in_a_directory() {
    let text = h_text();
    let dir = scratch_dir("corrupt");
    std::fs::copy(
        slice_path(Slice::Cool, Cms19File::He),
        dir.join("TABLE_HE_TP_v1"),
    )
    .unwrap();
    // A file of the published size that is not the published file (the slice, padded with a
    // comment line): checksum mismatch.
    let size = Cms19File::H.size_bytes_v1() as usize;
    let padded = format!("{text}#{}\n", " ".repeat(size - text.len() - 2));
    assert_eq!(padded.len(), size);
    std::fs::write(dir.join("TABLE_H_TP_v1"), &padded).unwrap();
    match Cms19::from_dir(&dir, Cms19Table::Ivl) {
        Err(Cms19Error::Checksum { expected, got, .. }) => {
            assert_eq!(expected, Cms19File::H.sha256_v1());
            assert_ne!(got, expected);
        }
        other => panic!("expected a checksum error, got {other:?}"),
    }
    // Without verification it loads, and the recorded checksum is the padded file's.
    let opts = Cms19Options {
        verify_checksums: false,
        ..Cms19Options::default()
    };
    let eos = Cms19::from_dir_with(&dir, Cms19Table::Ivl, opts).unwrap();
    assert_ne!(eos.checksums()[0].sha256_hex, Cms19File::H.sha256_v1());
    assert_eq!(eos.checksums()[0].size_bytes, size as u64);
    // Truncated: a size error when verifying, a parse error (file path, last line) when not.
    let lines: Vec<&str> = text.lines().collect();
    std::fs::write(dir.join("TABLE_H_TP_v1"), lines[..200].join("\n")).unwrap();
    assert!(matches!(
        Cms19::from_dir(&dir, Cms19Table::Ivl),
        Err(Cms19Error::Size {
            expected: 8_060_201,
            ..
        })
    ));
    match Cms19::from_dir_with(&dir, Cms19Table::Ivl, opts) {
        Err(Cms19Error::Parse { file, line, .. }) => {
            assert!(file.ends_with("TABLE_H_TP_v1"));
            assert_eq!(line, 200);
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn out_of_table_points_are_out_of_domain_not_clamped() {
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    let gpa = 1e10f64.ln();
    let cool = load_slice(Slice::Cool, Cms19Table::Ivl);
    let hot = load_slice(Slice::Hot, Cms19Table::Ivl);
    let cases = [
        // log T = 1.9 < 2.
        (&cool, -3.5 * LN_10 + gpa, 1.9 * LN_10, "log10 T outside"),
        // log T = 2.85, above the slice's last isotherm: its range is named.
        (&cool, -3.5 * LN_10 + gpa, 2.85 * LN_10, "[2.20, 2.80]"),
        // log P = 13.1 GPa > 13.
        (&cool, 13.1 * LN_10 + gpa, 2.5 * LN_10, "log10 P outside"),
        // log P = -4.3 GPa, below the slice's first pressure.
        (&cool, -4.3 * LN_10 + gpa, 2.5 * LN_10, "[-4.20, -3.00] GPa"),
        // log T = 7, log P = -3.2 GPa: rho ~ 4e-9 < 1e-8, masked.
        (&hot, -3.2 * LN_10 + gpa, 7.0 * LN_10, "unphysical"),
    ];
    for (eos, ln_p, ln_t, what) in cases {
        match eos.eval_pt(&comp, ln_p, ln_t) {
            Err(EosError::OutOfDomain { eos, reason, .. }) => {
                assert_eq!(eos, "cms19");
                assert!(reason.contains(what), "{reason}");
            }
            other => panic!("expected OutOfDomain ({what}), got {other:?}"),
        }
    }
    // Inside both slices the same composition evaluates.
    assert!(cool.eval_pt(&comp, -3.5 * LN_10 + gpa, 2.5 * LN_10).is_ok());
    assert!(hot.eval_pt(&comp, -2.0 * LN_10 + gpa, 7.0 * LN_10).is_ok());
    assert!(matches!(
        cool.eval_pt(&comp, f64::NAN, 8.0),
        Err(EosError::InvalidInput { what: "ln_p", .. })
    ));
    // Metals refused when they are not to be counted as helium.
    let strict = Cms19::from_dir_with(
        Slice::Cool.dir(),
        Cms19Table::Ivl,
        Cms19Options {
            metals_as_helium: false,
            ..slice_options()
        },
    )
    .unwrap();
    assert!(matches!(
        strict.eval_pt(&Composition::cr16(), -3.5 * LN_10 + gpa, 2.5 * LN_10),
        Err(EosError::Composition { .. })
    ));
}
