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
