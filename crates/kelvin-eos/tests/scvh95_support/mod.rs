#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Shared helpers for the SCvH95 integration tests: the reference tables from ../shared
//! (a missing file fails the test loudly).

use kelvin_eos::scvh95::{parse_table, RawTable};

/// The shared SCvH directory.
pub const SHARED_SCVH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/eos/scvh");

/// A shared SCvH file as text.
pub fn shared_text(name: &str) -> String {
    let path = format!("{SHARED_SCVH}/{name}");
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("reference table {path} is missing or unreadable: {e}"))
}

/// A shared SCvH table, parsed.
pub fn shared_table(name: &str) -> RawTable {
    parse_table(name, &shared_text(name)).unwrap()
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
