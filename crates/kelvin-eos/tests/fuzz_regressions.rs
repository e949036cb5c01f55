#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Inputs found by fuzzing (`fuzz/`, target `scvh95_table`), each a typed error now.

use kelvin_api::EosError;
use kelvin_eos::scvh95::parse_table;

fn truncated_error(text: &str) -> String {
    match parse_table("FUZZ_TAB", text) {
        Err(EosError::Table { table, reason, .. }) => {
            assert_eq!(table, "FUZZ_TAB");
            reason
        }
        other => panic!("expected a Table error, got {other:?}"),
    }
}

/// An isotherm header announcing 10^18 rows: the parser reserved room for them before reading
/// any and panicked with "capacity overflow" (`scvh95/parse.rs`, `Vec::with_capacity(n)`).
#[test]
fn a_huge_row_count_is_a_truncation_error_not_a_capacity_overflow() {
    let reason = truncated_error(" 2.10  1000000000000000000\n");
    assert!(reason.contains("truncated"), "{reason}");
}

/// 10^11 rows of 88 bytes: the reservation (8.8 TB) aborted the process ("memory allocation
/// failed") instead of panicking.
#[test]
fn a_row_count_beyond_memory_is_a_truncation_error_not_an_abort() {
    let row = |log_p: &str| {
        format!("  {log_p}  1.0E+00  0.0E+00  -5.7  8.8  10.1  -1.0  1.0  0.16  -0.05  0.31\n")
    };
    let reason = truncated_error(&format!(
        " 2.10  100000000000\n{}{}",
        row("4.00"),
        row("4.20")
    ));
    assert!(
        reason.contains("truncated") && reason.contains("after 2"),
        "{reason}"
    );
}
