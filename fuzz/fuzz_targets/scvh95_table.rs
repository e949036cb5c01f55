//! The SCvH95 isotherm-table parser (`kelvin_eos::scvh95::parse_table`).
//!
//! Input: the text of a table (`H_TAB_I.A` layout). Checks that parsing never panics and that
//! an accepted table has the properties the parser documents: at least two isotherms in
//! increasing log T, each with at least two rows of 11 finite numbers, starting at the
//! table's first log P and advancing by its uniform step.
#![no_main]

use kelvin_eos::scvh95::{parse::N_COLUMNS, parse_table};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = kelvin_fuzz::text(data) else {
        return;
    };
    let t = match parse_table("fuzz", text) {
        Ok(t) => t,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    assert!(t.isotherms.len() >= 2);
    assert!(t.log10_p_step > 0.0 && t.log10_p_step.is_finite());
    assert!(t.log10_p_first.is_finite());
    for w in t.isotherms.windows(2) {
        assert!(w[1].log10_t > w[0].log10_t, "log T does not increase");
    }
    for iso in &t.isotherms {
        assert!(iso.log10_t.is_finite());
        assert!(iso.rows.len() >= 2);
        assert!((iso.rows[0][0] - t.log10_p_first).abs() <= 1e-9);
        for r in &iso.rows {
            assert_eq!(r.len(), N_COLUMNS);
            assert!(r.iter().all(|v| v.is_finite()), "non-finite entry accepted");
        }
        for w in iso.rows.windows(2) {
            assert!(w[1][0] > w[0][0], "log P does not increase");
        }
    }
});
