//! Embedded tables: provenance (checksums), nodes reproduced, agreement of MESA's low-T table
//! with the raw Freedman et al. (2008) points, and parser errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use approx::assert_abs_diff_eq;
use common::{data_file, ln_rho_of, ln_t_of, plain_mesa, plain_opal};
use kelvin_api::{Composition, KapError, Opacity};
use kelvin_kap::freedman08::LOWT_FREEDMAN11_Z002;
use kelvin_kap::opal_gs98::{OPAL_GS98_FILES, OPAL_X, OPAL_Z};
use kelvin_kap::{
    parse_freedman08_raw, parse_mesa_kap, parse_opal_txt, Freedman08, FreedmanZScaling, OpalGs98,
};
use sha2::{Digest, Sha256};
use std::f64::consts::LN_10;

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The embedded strings are the files of `data/` whose SHA-256 `SHA256SUMS` records (the
/// digests of the shared originals, see `data/README.md`), and every listed file is embedded.
#[test]
fn embedded_tables_match_sha256sums() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data");
    let sums = std::fs::read_to_string(format!("{dir}/SHA256SUMS")).unwrap();
    let mut embedded: Vec<(&str, &str)> =
        vec![("lowT_Freedman11_z0.02.data", LOWT_FREEDMAN11_Z002)];
    for row in OPAL_GS98_FILES {
        embedded.extend(row);
    }
    assert_eq!(sums.lines().count(), embedded.len());
    for (name, text) in embedded {
        let line = sums
            .lines()
            .find(|l| l.ends_with(name))
            .unwrap_or_else(|| panic!("{name} not in SHA256SUMS"));
        let want = line.split_whitespace().next().unwrap();
        assert_eq!(hex(&Sha256::digest(text.as_bytes())), want, "{name}");
        // The file on disk (checked against SHA256SUMS by `data_file`) is the embedded text.
        assert_eq!(text, data_file(name), "{name}");
    }
}

/// The test-only reference files in `tests/data/` match their `SHA256SUMS`, which lists
/// exactly the files there besides the README.
#[test]
fn test_data_files_match_sha256sums() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    let sums = std::fs::read_to_string(format!("{dir}/SHA256SUMS")).unwrap();
    let mut listed: Vec<&str> = sums
        .lines()
        .map(|l| l.split_once("  ").unwrap().1)
        .collect();
    listed.sort_unstable();
    let mut present: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n != "SHA256SUMS" && n != "README.md")
        .collect();
    present.sort_unstable();
    assert_eq!(listed, present);
    for name in listed {
        assert!(!data_file(name).is_empty(), "{name}");
    }
}

#[test]
fn freedman_table_nodes_are_reproduced() {
    // Every one of the 125 x 86 published nodes of MESA's lowT_Freedman11_z0.02 table.
    let (log_t, log_r, vals) = plain_mesa(&data_file("lowT_Freedman11_z0.02.data"));
    assert_eq!((log_t.len(), log_r.len()), (125, 86));
    let kap = Freedman08::new(FreedmanZScaling::Unscaled).unwrap();
    let comp = Composition::cr16();
    let mut n = 0;
    for (i, &t) in log_t.iter().enumerate() {
        for (j, &r) in log_r.iter().enumerate() {
            let s = kap.kappa(&comp, ln_rho_of(r, t), ln_t_of(t)).unwrap();
            // Tolerance: rounding of log R through ln rho (~1e-15) times slopes <= ~10.
            assert_abs_diff_eq!(s.ln_kappa / LN_10, vals[i][j], epsilon = 1e-10);
            n += 1;
        }
    }
    assert_eq!(n, 125 * 86);
}

#[test]
fn opal_table_nodes_are_reproduced_for_all_six_compositions() {
    let kap = OpalGs98::new().unwrap();
    for (ix, row) in OPAL_GS98_FILES.iter().enumerate() {
        for (iz, (name, _)) in row.iter().enumerate() {
            let (log_t, log_r, vals) = plain_opal(&data_file(name));
            assert_eq!((log_t.len(), log_r.len()), (70, 19), "{name}");
            let comp = Composition {
                x: OPAL_X[ix],
                y: 1.0 - OPAL_X[ix] - OPAL_Z[iz],
                z: OPAL_Z[iz],
            };
            let (mut checked, mut skipped) = (0, 0);
            for (i, &t) in log_t.iter().enumerate() {
                for (j, &r) in log_r.iter().enumerate() {
                    let want = vals[i][j];
                    match kap.kappa(&comp, ln_rho_of(r, t), ln_t_of(t)) {
                        Ok(s) => {
                            assert_abs_diff_eq!(s.ln_kappa / LN_10, want, epsilon = 1e-10);
                            checked += 1;
                        }
                        Err(KapError::OutOfDomain { .. }) => {
                            // Only missing entries, or nodes whose cell touches one.
                            let touches_nan = want.is_nan()
                                || vals.get(i + 1).is_some_and(|v| v[j].is_nan())
                                || vals[i].get(j + 1).is_some_and(|v| v.is_nan())
                                || vals
                                    .get(i + 1)
                                    .and_then(|v| v.get(j + 1))
                                    .is_some_and(|v| v.is_nan());
                            assert!(touches_nan, "{name}: node ({t}, {r}) unavailable");
                            skipped += 1;
                        }
                        Err(e) => panic!("{name}: {e}"),
                    }
                }
            }
            assert!(
                checked >= 70 * 19 - 60,
                "{name}: only {checked} nodes checked"
            );
            assert!(
                skipped > 0,
                "{name}: the missing high-T corner was not seen"
            );
        }
    }
}

#[test]
fn opal_interpolation_at_cr16_composition_is_linear_in_log_kappa_between_x_tables() {
    // CR16: X = 0.72, Z = 0.03 (a tabulated Z): log kappa = 0.8 t(0.70, 0.03) + 0.2 t(0.80, 0.03)
    // at the published nodes. Both the cached (Cr16 default) and the per-call path.
    let (log_t, log_r, a) = plain_opal(&data_file("opal_gs98_X0.70_Z0.03.txt"));
    let (_, _, b) = plain_opal(&data_file("opal_gs98_X0.80_Z0.03.txt"));
    let comp = Composition::cr16();
    let direct = OpalGs98::new().unwrap();
    let cached = OpalGs98::with_cache(comp.x, comp.z).unwrap();
    let mut n = 0;
    for (i, &t) in log_t.iter().enumerate().take(40) {
        for (j, &r) in log_r.iter().enumerate() {
            let want = 0.8 * a[i][j] + 0.2 * b[i][j];
            for k in [&direct, &cached] {
                let s = k.kappa(&comp, ln_rho_of(r, t), ln_t_of(t)).unwrap();
                assert_abs_diff_eq!(s.ln_kappa / LN_10, want, epsilon = 1e-9);
            }
            n += 1;
        }
    }
    assert_eq!(n, 40 * 19);
}

#[test]
fn opal_interpolation_in_z_is_linear_in_log_kappa() {
    // Z = 0.025, X = 0.70: halfway between the Z = 0.02 and 0.03 tables in log kappa.
    let (log_t, log_r, a) = plain_opal(&data_file("opal_gs98_X0.70_Z0.02.txt"));
    let (_, _, b) = plain_opal(&data_file("opal_gs98_X0.70_Z0.03.txt"));
    let comp = Composition {
        x: 0.70,
        y: 0.275,
        z: 0.025,
    };
    let kap = OpalGs98::new().unwrap();
    for i in [0usize, 5, 17, 33] {
        for j in [0usize, 7, 18] {
            let s = kap
                .kappa(&comp, ln_rho_of(log_r[j], log_t[i]), ln_t_of(log_t[i]))
                .unwrap();
            assert_abs_diff_eq!(
                s.ln_kappa / LN_10,
                0.5 * (a[i][j] + b[i][j]),
                epsilon = 1e-9
            );
        }
    }
}

#[test]
fn mesa_freedman11_table_agrees_with_the_raw_freedman08_points() {
    // The raw Freedman, Marley & Lodders (2008) [M/H] = 0 table: 324 (T, P, rho, kappa_R)
    // rows. MESA's table is the 2011 update of the same calculation, so it is not expected to
    // reproduce the 2008 numbers exactly; the bounds (rms 0.1 dex, max 0.3 dex, |mean| 0.05
    // dex) catch a mis-parsed or mis-labelled axis, which would give errors of dex.
    // Measured: 292 points inside the table, mean +0.017, rms 0.071, max 0.272 dex.
    let raw = parse_freedman08_raw(
        "Freedman2008_MH0.0_datafile1.txt",
        &data_file("Freedman2008_MH0.0_datafile1.txt"),
    )
    .unwrap();
    assert_eq!(raw.len(), 324);
    let kap = Freedman08::new(FreedmanZScaling::Unscaled).unwrap();
    let comp = Composition::cr16();
    let (mut n, mut sum, mut sum2, mut max) = (0usize, 0.0, 0.0, 0.0f64);
    for p in &raw {
        let Ok(s) = kap.kappa_rho_t(&comp, p.rho_g_cm3, p.t_k) else {
            continue;
        };
        let d = s.ln_kappa / LN_10 - p.kappa_ross_cm2_g.log10();
        n += 1;
        sum += d;
        sum2 += d * d;
        max = max.max(d.abs());
    }
    let (mean, rms) = (sum / n as f64, (sum2 / n as f64).sqrt());
    assert!(n >= 280, "only {n} raw points inside the table");
    assert!(mean.abs() < 0.05, "mean {mean}");
    assert!(rms < 0.1, "rms {rms}");
    assert!(max < 0.3, "max {max}");
}

#[test]
fn parsers_name_the_table_and_line_of_malformed_text() {
    let good = LOWT_FREEDMAN11_Z002;
    // A bad token on the first data row (line 8).
    let bad = good.replacen("  -7.981", "  -7.9x1", 1);
    match parse_mesa_kap("t.data", &bad) {
        Err(KapError::Table {
            table,
            line,
            reason,
        }) => {
            assert_eq!(table, "t.data");
            assert_eq!(line, 8);
            assert!(reason.contains("-7.9x1"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // A truncated file: rows missing.
    let cut: String = good.lines().take(50).collect::<Vec<_>>().join("\n");
    match parse_mesa_kap("t.data", &cut) {
        Err(KapError::Table { reason, .. }) => assert!(reason.contains("log T rows"), "{reason}"),
        other => panic!("{other:?}"),
    }
    // A short row.
    let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
    lines[20] = lines[20].rsplit_once(' ').unwrap().0.to_string();
    match parse_mesa_kap("t.data", &lines.join("\n")) {
        Err(KapError::Table { line, reason, .. }) => {
            assert_eq!(line, 21);
            assert!(reason.contains("expected 1 + 86"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // No header at all.
    assert!(matches!(
        parse_mesa_kap("t.data", "1 2 3\n4 5 6\n"),
        Err(KapError::Table { .. })
    ));
    // OPAL layout: non-increasing log R, wrong row length, missing header.
    let (_, opal) = OPAL_GS98_FILES[0][0];
    let bad = opal.replacen("-7.5 -7.0", "-7.0 -7.5", 1);
    match parse_opal_txt("o.txt", &bad, 0.7, 0.02) {
        Err(KapError::Table {
            table,
            line,
            reason,
        }) => {
            assert_eq!((table.as_str(), line), ("o.txt", 4));
            assert!(reason.contains("increasing"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    let mut lines: Vec<String> = opal.lines().map(str::to_string).collect();
    lines[6].push_str(" 0.1");
    match parse_opal_txt("o.txt", &lines.join("\n"), 0.7, 0.02) {
        Err(KapError::Table { line, .. }) => assert_eq!(line, 7),
        other => panic!("{other:?}"),
    }
    assert!(parse_opal_txt("o.txt", "# only a comment\n", 0.7, 0.02).is_err());
    // Raw Freedman layout: a row with a negative density.
    let raw = "header\n  75 3E+02 1.1277E-07 2.5619E-06 7.1083E-06\n  75 3E+03 -1.1E-06 2.5E-05 6.4E-05\n";
    match parse_freedman08_raw("f.txt", raw) {
        Err(KapError::Table { line, reason, .. }) => {
            assert_eq!(line, 3);
            assert!(reason.contains("column 3"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    let raw = "header\n  75 3E+02 1.1277E-07 2.5619E-06 7.1083E-06\n  75 3E+03 oops\n";
    assert!(matches!(
        parse_freedman08_raw("f.txt", raw),
        Err(KapError::Table { line: 3, .. })
    ));
    assert!(parse_freedman08_raw("f.txt", "no data\n").is_err());
}
