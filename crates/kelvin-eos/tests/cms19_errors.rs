//! Bad input to the CMS19 / CD21 reader: typed errors naming the file, line, path or
//! environment variable.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::f64::consts::LN_10;
use std::path::{Path, PathBuf};

use kelvin_api::{Composition, Eos, EosError};
use kelvin_eos::cms19::{
    Cms19, Cms19Error, Cms19File, Cms19Grid, Cms19Options, Cms19Table, KELVIN_DATA_ENV,
};

const DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/eos/cms19"
);

fn h_text() -> String {
    let path = format!("{DIR}/TABLE_H_TP_v1");
    std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("CMS19 test data missing: {path} ({e}); expected shared/data/eos/cms19")
    })
}

/// A fresh, empty scratch directory under the system temp dir.
fn scratch_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("kelvin_cms19_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_real_file_parses() {
    let g = Cms19Grid::parse("TABLE_H_TP_v1", &h_text()).unwrap();
    // First data row of the file: log T = 2, log P = -9, log rho = -8.51378.
    let r = g.raw_row(0, 0).unwrap();
    assert_eq!((r[0], r[1], r[2]), (2.0, -9.0, -8.51378));
    assert!(g.raw_row(121, 0).is_none());
    // That node is below log rho = -8: masked (README_DirEOS2019 warning).
    assert!(g.is_masked(0, 0));
}

#[test]
fn truncated_file_is_a_parse_error_at_its_last_line() {
    let text = h_text();
    let lines: Vec<&str> = text.lines().collect();
    let cut = lines[..30_000].join("\n");
    match Cms19Grid::parse("cut", &cut) {
        Err(Cms19Error::Parse { file, line, reason }) => {
            assert_eq!(file, "cut");
            assert_eq!(line, 30_000);
            assert!(reason.contains("truncated"), "{reason}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    // A row cut in the middle: wrong number of columns, at that line.
    let mut partial: Vec<String> = lines[..500].iter().map(|s| s.to_string()).collect();
    let last = partial.last_mut().unwrap();
    last.truncate(40);
    match Cms19Grid::parse("partial", &partial.join("\n")) {
        Err(Cms19Error::Parse { line, reason, .. }) => {
            assert_eq!(line, 500);
            assert!(reason.contains("expected 10"), "{reason}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    assert!(matches!(
        Cms19Grid::parse("empty", ""),
        Err(Cms19Error::Parse { line: 0, .. })
    ));
}

#[test]
fn garbage_number_is_a_parse_error_naming_line_and_column() {
    let text = h_text();
    let mut lines: Vec<String> = text.lines().map(|s| s.to_string()).collect();
    // Line 1000 (1-based) is a data row; corrupt its third number.
    assert!(!lines[999].trim_start().starts_with('#'));
    let toks: Vec<String> = lines[999].split_whitespace().map(String::from).collect();
    lines[999] = lines[999].replacen(&toks[2], "0.12x456E+01", 1);
    match Cms19Grid::parse("garbage", &lines.join("\n")) {
        Err(Cms19Error::Parse { line, reason, .. }) => {
            assert_eq!(line, 1000);
            assert!(
                reason.contains("column 3") && reason.contains("0.12x456E+01"),
                "{reason}"
            );
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    // A row off the grid (log P changed) is refused too.
    let mut lines2: Vec<String> = text.lines().map(|s| s.to_string()).collect();
    lines2[999] = lines2[999].replacen(&toks[1], "0.555555E+01", 1);
    assert!(matches!(
        Cms19Grid::parse("offgrid", &lines2.join("\n")),
        Err(Cms19Error::Parse { line: 1000, .. })
    ));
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
    // shared/data/eos holds a cms19/ folder: accepted as the data directory.
    let parent = Path::new(DIR).parent().unwrap();
    std::env::set_var(KELVIN_DATA_ENV, parent);
    let eos = Cms19::from_env(Cms19Table::Ivl).unwrap();
    assert_eq!(
        eos.checksums()[0].path,
        parent.join("cms19").join("TABLE_H_TP_v1")
    );
    std::env::remove_var(KELVIN_DATA_ENV);
}

#[test]
fn corrupted_or_truncated_file_in_a_directory() {
    let text = h_text();
    let he = std::fs::read(format!("{DIR}/TABLE_HE_TP_v1")).unwrap();
    let dir = scratch_dir("corrupt");
    std::fs::write(dir.join("TABLE_HE_TP_v1"), &he).unwrap();
    // Same size, one digit changed: checksum mismatch.
    let changed = text.replacen("-0.851378E+01", "-0.851379E+01", 1);
    assert_eq!(changed.len(), text.len());
    std::fs::write(dir.join("TABLE_H_TP_v1"), &changed).unwrap();
    match Cms19::from_dir(&dir, Cms19Table::Ivl) {
        Err(Cms19Error::Checksum { expected, got, .. }) => {
            assert_eq!(expected, Cms19File::H.sha256_v1());
            assert_ne!(got, expected);
        }
        other => panic!("expected a checksum error, got {other:?}"),
    }
    // Without verification it loads, and the recorded checksum is the changed file's.
    let opts = Cms19Options {
        verify_checksums: false,
        ..Cms19Options::default()
    };
    let eos = Cms19::from_dir_with(&dir, Cms19Table::Ivl, opts).unwrap();
    assert_ne!(eos.checksums()[0].sha256_hex, Cms19File::H.sha256_v1());
    // Truncated: a size error when verifying, a parse error (file path, last line) when not.
    let lines: Vec<&str> = text.lines().collect();
    std::fs::write(dir.join("TABLE_H_TP_v1"), lines[..20_000].join("\n")).unwrap();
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
            assert_eq!(line, 20_000);
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn out_of_table_points_are_out_of_domain_not_clamped() {
    let eos = Cms19::from_dir(DIR, Cms19Table::Ivl).unwrap();
    let comp = Composition::from_y_z(0.275, 0.0).unwrap();
    let gpa = 1e10f64.ln();
    let cases = [
        // log T = 1.9 < 2.
        (-3.0 * LN_10 + gpa, 1.9 * LN_10, "log10 T"),
        // log P = 13.1 GPa > 13.
        (13.1 * LN_10 + gpa, 5.0 * LN_10, "log10 P"),
        // log T = 3, log P = -8 GPa: rho ~ 1e-10 < 1e-8, masked.
        (-8.0 * LN_10 + gpa, 3.0 * LN_10, "unphysical"),
    ];
    for (ln_p, ln_t, what) in cases {
        match eos.eval_pt(&comp, ln_p, ln_t) {
            Err(EosError::OutOfDomain { eos, reason, .. }) => {
                assert_eq!(eos, "cms19");
                assert!(reason.contains(what), "{reason}");
            }
            other => panic!("expected OutOfDomain ({what}), got {other:?}"),
        }
    }
    assert!(matches!(
        eos.eval_pt(&comp, f64::NAN, 8.0),
        Err(EosError::InvalidInput { what: "ln_p", .. })
    ));
    // Metals refused when they are not to be counted as helium.
    let strict = Cms19::from_dir_with(
        DIR,
        Cms19Table::Ivl,
        Cms19Options {
            metals_as_helium: false,
            ..Cms19Options::default()
        },
    )
    .unwrap();
    assert!(matches!(
        strict.eval_pt(&Composition::cr16(), 20.0, 8.0),
        Err(EosError::Composition { .. })
    ));
}
