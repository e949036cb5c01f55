#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Shared helpers for the SCvH95 integration tests: the reference tables read from the
//! project's copies in `data/scvh95/` (byte copies of the published files, provenance in its
//! README), each checked against its SHA-256 in `data/scvh95/SHA256SUMS` before use; a missing
//! or changed file fails the test loudly.

use kelvin_eos::scvh95::{parse_table, RawTable};
use sha2::{Digest, Sha256};

/// The directory of the SCvH95 files (the same bytes the library embeds).
pub const SCVH_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/scvh95");

/// The SHA-256 recorded for `name` in `data/scvh95/SHA256SUMS`.
pub fn recorded_sha256(name: &str) -> String {
    let path = format!("{SCVH_DIR}/SHA256SUMS");
    let sums = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{path} is missing or unreadable: {e}"));
    sums.lines()
        .filter_map(|l| l.split_once("  "))
        .find(|(_, f)| *f == name)
        .map(|(sum, _)| sum.to_string())
        .unwrap_or_else(|| panic!("{name} is not listed in {path}"))
}

/// An SCvH95 file as text, after checking its bytes against the recorded SHA-256.
pub fn reference_text(name: &str) -> String {
    let path = format!("{SCVH_DIR}/{name}");
    let bytes = std::fs::read(&path)
        .unwrap_or_else(|e| panic!("reference table {path} is missing or unreadable: {e}"));
    let got: String = Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(
        got,
        recorded_sha256(name),
        "{path} differs from the SHA-256 recorded in SHA256SUMS (the published file's)"
    );
    String::from_utf8(bytes).unwrap_or_else(|e| panic!("{path} is not text: {e}"))
}

/// An SCvH95 table, parsed from the checked file.
pub fn reference_table(name: &str) -> RawTable {
    parse_table(name, &reference_text(name)).unwrap()
}

/// Central-difference check of the exact partials of ln ρ, s, u and ∇_ad at state `s` from
/// the four states a step `h` away in ln P (`pp`, `pm`) and ln T (`tp`, `tm`): the analytic
/// partial must match within 2e-4 of itself plus 1e-4 of the field's scale (the
/// finite-difference error at h = 1e-6 is ~1e-10 of the value; cells straddled by the
/// stencil are smooth only to C¹, which the relative term covers). `lp`, `lt` (log10) name
/// the point in the message.
#[allow(clippy::too_many_arguments)]
pub fn check_fd_partials(
    s: &kelvin_api::EosState,
    pp: &kelvin_api::EosState,
    pm: &kelvin_api::EosState,
    tp: &kelvin_api::EosState,
    tm: &kelvin_api::EosState,
    h: f64,
    lp: f64,
    lt: f64,
) -> Result<(), proptest::test_runner::TestCaseError> {
    type Getter = fn(&kelvin_api::EosState) -> kelvin_api::Dpt;
    let fields: [(&str, Getter, f64); 4] = [
        ("ln_rho", |s| s.ln_rho, 1.0),
        ("s", |s| s.s, s.s.val),
        ("u", |s| s.u, s.u.val),
        ("grad_ad", |s| s.grad_ad, 1.0),
    ];
    for (name, f, scale) in fields {
        let fd_p = (f(pp).val - f(pm).val) / (2.0 * h);
        let fd_t = (f(tp).val - f(tm).val) / (2.0 * h);
        let an = f(s);
        for (a, b, d) in [(an.d_ln_p, fd_p, "P"), (an.d_ln_t, fd_t, "T")] {
            proptest::prop_assert!(
                (a - b).abs() <= 2e-4 * a.abs() + 1e-4 * scale,
                "{name} d/dln{d} at log P {lp}, log T {lt}: {a} vs FD {b}"
            );
        }
    }
    Ok(())
}
