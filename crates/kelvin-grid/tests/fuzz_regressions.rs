//! Inputs found by fuzzing (`fuzz/`, target `grid_parquet`): damaged `grid.parquet` files that
//! made the Parquet reader panic, each a typed error now.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin_grid::{GridError, GridTable};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// The reason of the `ParquetLayout` error that both readers (`read_parquet`, and `read_any` as
/// `kelvin grid merge` uses it) return for the file.
fn layout_error(name: &str) -> String {
    let path = data(name);
    let mut reasons = Vec::new();
    for result in [GridTable::read_parquet(&path), GridTable::read_any(&path)] {
        match result {
            Err(GridError::ParquetLayout { path: p, reason }) => {
                assert_eq!(p, path);
                reasons.push(reason);
            }
            other => panic!("{name}: expected a ParquetLayout error, got {other:?}"),
        }
    }
    assert_eq!(reasons[0], reasons[1]);
    reasons.remove(0)
}

/// A footer whose column chunk starts at a negative offset: the reader's
/// `ColumnChunkMetaData::byte_range` asserted "column start and length should not be
/// negative".
#[test]
fn a_negative_column_chunk_offset_is_a_layout_error() {
    let reason = layout_error("fuzz_negative_chunk_offset.parquet");
    assert!(reason.contains("does not lie inside the file"), "{reason}");
}

/// A page of a 64-bit column declared BYTE_STREAM_SPLIT with a short body: the reader's
/// decoder indexed out of bounds ("index out of bounds: the len is 5 but the index is 5").
#[test]
fn a_panic_of_the_parquet_decoder_is_a_layout_error() {
    let reason = layout_error("fuzz_byte_stream_split.parquet");
    assert!(reason.contains("the Parquet reader failed"), "{reason}");
}
