//! The grid-table CSV reader (`crates/kelvin-grid/src/csv.rs` through
//! `kelvin_grid::GridTable::from_csv_str`, what `kelvin grid merge` and `--resume` read).
//!
//! Input: the text of a `grid.csv`. Checks that reading never panics and that an accepted
//! table survives, unchanged, the round trips the grid tools make: written as CSV and read
//! again (equal bit for bit), written as Parquet and read again (the same CSV text), and
//! merged with itself (refused as duplicate rows) or alone (unchanged).
#![no_main]

use kelvin_grid::{merge, GridTable};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    kelvin_fuzz::allow_caught_parquet_panics();
    let Some(text) = kelvin_fuzz::text(data) else {
        return;
    };
    let t = match GridTable::from_csv_str(text, Path::new("fuzz.csv")) {
        Ok(t) => t,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let csv = t.to_csv_string();
    let back = match GridTable::from_csv_str(&csv, Path::new("round trip.csv")) {
        Ok(b) => b,
        Err(e) => panic!("a table read from CSV does not read back: {e}\n--- text ---\n{csv}"),
    };
    assert!(back == t, "CSV round trip changed the table");
    assert_eq!(back.to_csv_string(), csv);

    match merge(std::slice::from_ref(&t)) {
        Ok(m) => assert_eq!(m.to_csv_string(), csv, "merging one table changed it"),
        Err(e) => {
            let _ = e.to_string();
        }
    }
    if !t.rows.is_empty() {
        assert!(
            merge(&[t.clone(), t.clone()]).is_err(),
            "a table merged with itself: duplicate rows not refused"
        );
    }

    let pq = kelvin_fuzz::scratch_dir().join("grid_csv.parquet");
    match t.write_parquet(&pq) {
        Ok(()) => match GridTable::read_parquet(&pq) {
            Ok(p) => assert_eq!(
                p.to_csv_string(),
                csv,
                "Parquet round trip changed the table"
            ),
            Err(e) => panic!("a table written as Parquet does not read back: {e}"),
        },
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
