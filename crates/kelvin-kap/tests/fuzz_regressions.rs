#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Inputs found by fuzzing (`fuzz/`, target `kap_mesa`), each a typed error now.

use kelvin_api::KapError;
use kelvin_kap::parse_mesa_kap;

/// A form-1 header with logRs = 20000 (and a log R line of 20000 values) and logTs = 999999:
/// the parser reserved logTs × logRs values (160 GB) from the header counts before reading a
/// single row, which aborted the process ("memory allocation failed"; under the fuzzer's
/// 2 GB limit already at logRs = 300).
#[test]
fn header_counts_beyond_the_text_are_a_row_count_error_not_an_allocation() {
    let n_r = 20_000;
    let r: Vec<String> = (0..n_r)
        .map(|k| format!("{:.3}", -8.0 + 0.001 * k as f64))
        .collect();
    let text = format!(
        "huge counts\n\
         form version X Z logRs logR_min logR_max logTs logT_min logT_max\n\
         1 37 0.7 0.02 {n_r} {} {} 999999 2.0 4.0\n\n{}\n2.0 {}\n",
        r[0],
        r[n_r - 1],
        r.join(" "),
        vec!["-3.0"; n_r].join(" ")
    );
    match parse_mesa_kap("FUZZ.data", &text) {
        Err(KapError::Table { table, reason, .. }) => {
            assert_eq!(table, "FUZZ.data");
            assert!(reason.contains("header says 999999"), "{reason}");
        }
        other => panic!("expected a Table error, got {other:?}"),
    }
}
