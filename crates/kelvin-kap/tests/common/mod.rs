//! Helpers shared by the integration tests (included with `mod common;`).
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

/// The directories of the files the tests read, each with a `SHA256SUMS`: the tables embedded
/// in the library (`data/`) and the test-only reference files (`tests/data/`); provenance in
/// their READMEs.
const DATA_DIRS: [&str; 2] = [
    concat!(env!("CARGO_MANIFEST_DIR"), "/data"),
    concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data"),
];

/// Reads a data file by name from `data/` or `tests/data/` and checks its bytes against the
/// SHA-256 recorded for it in that directory's `SHA256SUMS` (the digest of the original, see
/// the README there); a missing, unlisted or changed file fails the test loudly.
pub fn data_file(name: &str) -> String {
    for dir in DATA_DIRS {
        let path = format!("{dir}/{name}");
        if !std::path::Path::new(&path).is_file() {
            continue;
        }
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("data file {path} is unreadable: {e}"));
        let sums = std::fs::read_to_string(format!("{dir}/SHA256SUMS"))
            .unwrap_or_else(|e| panic!("{dir}/SHA256SUMS is required by this test: {e}"));
        let want = sums
            .lines()
            .filter_map(|l| l.split_once("  "))
            .find(|(_, f)| *f == name)
            .map(|(sum, _)| sum)
            .unwrap_or_else(|| panic!("{name} is not listed in {dir}/SHA256SUMS"));
        assert_eq!(
            sha256_hex(text.as_bytes()),
            want,
            "{path} differs from the checksum recorded in SHA256SUMS"
        );
        return text;
    }
    panic!("data file {name} is required by this test: not found in {DATA_DIRS:?}")
}

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// ln ρ from (log10 R, log10 T): log10 ρ = log10 R + 3 log10 T − 18.
pub fn ln_rho_of(log10_r: f64, log10_t: f64) -> f64 {
    (log10_r + 3.0 * log10_t - 18.0) * std::f64::consts::LN_10
}

/// ln T from log10 T.
pub fn ln_t_of(log10_t: f64) -> f64 {
    log10_t * std::f64::consts::LN_10
}

/// A plain whitespace parse of a MESA kap "form 1" table (independent of the crate's parser):
/// (log T, log R, values[i][j]).
pub fn plain_mesa(text: &str) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let lines: Vec<&str> = text.lines().collect();
    let log_r: Vec<f64> = lines[5]
        .split_whitespace()
        .map(|s| s.parse().unwrap())
        .collect();
    let mut log_t = Vec::new();
    let mut vals = Vec::new();
    for l in &lines[7..] {
        if l.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
        log_t.push(v[0]);
        vals.push(v[1..].to_vec());
    }
    (log_t, log_r, vals)
}

/// A plain parse of the OPAL text layout: (log T, log R, values[i][j] with NaN).
pub fn plain_opal(text: &str) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let mut rows = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let log_r: Vec<f64> = rows
        .next()
        .unwrap()
        .split_whitespace()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let mut log_t = Vec::new();
    let mut vals = Vec::new();
    for l in rows {
        let v: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
        log_t.push(v[0]);
        vals.push(v[1..].to_vec());
    }
    (log_t, log_r, vals)
}
