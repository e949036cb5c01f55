//! The grid-table Parquet reader (`crates/kelvin-grid/src/parquet_io.rs` through
//! `kelvin_grid::GridTable::read_parquet` / `read_any`).
//!
//! Input: the bytes of a `grid.parquet`. Checks that reading returns a table or a typed error
//! (a panic of the Parquet reader itself must be caught by kelvin and returned as an error:
//! see `kelvin_fuzz::allow_caught_parquet_panics`), and that an accepted table writes as CSV
//! and reads back with the same text.
#![no_main]

use kelvin_grid::GridTable;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    kelvin_fuzz::allow_caught_parquet_panics();
    let path = kelvin_fuzz::scratch_dir().join("grid_parquet.parquet");
    kelvin_fuzz::write_file(&path, data);
    let t = match GridTable::read_any(&path) {
        Ok(t) => t,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let csv = t.to_csv_string();
    match GridTable::from_csv_str(&csv, Path::new("round trip.csv")) {
        Ok(b) => assert_eq!(b.to_csv_string(), csv, "CSV round trip changed the table"),
        Err(e) => panic!("a table read from Parquet does not read back as CSV: {e}\n{csv}"),
    }
});
