//! The CMS19/CD21 table reader (`kelvin_eos::cms19::Cms19Grid::parse`) on raw text.
//!
//! Input: the text of a table file: the published grid or a rectangular sub-grid of it (the
//! seeds are the first rows of the published files and small sub-grids cut from them). Checks
//! that parsing never panics and that an accepted table answers node and point queries.
//! `cms19_values` fuzzes the values of well-formed tables and the EOS built from them.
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
            let (t0, t1) = g.log10_t_range();
            let (p0, p1) = g.log10_p_gpa_range();
            assert!(t0 < t1 && p0 < p1, "empty ranges {t0}..{t1}, {p0}..{p1}");
            let _ = (g.raw_row(0, 0), g.is_masked(N_T - 1, N_P - 1));
            let ln10 = std::f64::consts::LN_10;
            let mid = (0.5 * (p0 + p1) + 10.0) * ln10;
            if let Some(p) = g.point(mid, 0.5 * (t0 + t1) * ln10) {
                assert!(p.ln_rho.val.is_finite(), "{p:?}");
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
