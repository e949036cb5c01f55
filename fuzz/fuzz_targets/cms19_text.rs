//! The CMS19/CD21 table reader (`kelvin_eos::cms19::Cms19Grid::parse`) on raw text.
//!
//! Input: the text of a table file. A complete table has 121 × 441 rows (8 MB), far beyond
//! what a mutation of raw text reaches; this target exercises the line-by-line structure
//! checks (headers, row counts, columns, grid coordinates, truncation). `cms19_values`
//! fuzzes complete tables. Checks that parsing never panics.
#![no_main]

use kelvin_eos::cms19::{Cms19Grid, N_P, N_T};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = kelvin_fuzz::text(data) else {
        return;
    };
    match Cms19Grid::parse("fuzz", text) {
        Ok(g) => {
            assert!(g.n_masked() <= N_T * N_P);
            let _ = g.point(30.0, 8.0);
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
