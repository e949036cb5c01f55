//! The OPAL table parser (`kelvin_kap::parse_opal_txt`, the layout of the embedded
//! `opal_gs98_X*_Z*.txt` tables read by `kelvin_kap::OpalGs98`).
//!
//! Input: the text of a table. Checks that parsing never panics; that an accepted table has
//! strictly increasing axes of at least two points and no infinite log κ (missing entries
//! are NaN); and that it evaluates at its nodes, cell centres and just outside its edges to a
//! finite value or `None`.
#![no_main]

use kelvin_fuzz::{check_table_eval, probe_indices, probe_points};
use kelvin_kap::parse_opal_txt;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = kelvin_fuzz::text(data) else {
        return;
    };
    let t = match parse_opal_txt("fuzz", text, 0.70, 0.02) {
        Ok(t) => t,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let (r, tt) = (t.log10_r(), t.log10_t());
    assert!(r.len() >= 2 && tt.len() >= 2);
    assert!(r.windows(2).all(|w| w[1] > w[0]), "log R not increasing");
    assert!(tt.windows(2).all(|w| w[1] > w[0]), "log T not increasing");
    for &i in &probe_indices(tt.len()) {
        for &j in &probe_indices(r.len()) {
            assert!(!t.node(i, j).is_infinite(), "infinite node ({i}, {j})");
        }
    }
    check_table_eval(&t, &probe_points(&t));
});
