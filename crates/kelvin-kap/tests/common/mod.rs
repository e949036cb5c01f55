//! Helpers shared by the integration tests (included with `mod common;`).
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

/// Reads a file under the project's `shared/` directory; fails loudly if it is missing.
pub fn shared(rel: &str) -> String {
    let path = format!("{}/../../../shared/{rel}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("shared data file {path} is required by this test: {e}"))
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
