//! The SCvH95 coexistence-curve parser (`kelvin_eos::scvh95::parse_rho_crit`, `RHO_CRIT`).
//!
//! Input: the text of the file. Checks that parsing never panics and that an accepted curve
//! has at least two points of finite numbers in strictly increasing log T.
#![no_main]

use kelvin_eos::scvh95::parse_rho_crit;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = kelvin_fuzz::text(data) else {
        return;
    };
    let pts = match parse_rho_crit("fuzz", text) {
        Ok(p) => p,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    assert!(pts.len() >= 2);
    for p in &pts {
        assert!(
            p.log10_t.is_finite()
                && p.log10_p.is_finite()
                && p.log10_rho_1.is_finite()
                && p.log10_rho_2.is_finite()
        );
    }
    for w in pts.windows(2) {
        assert!(w[1].log10_t > w[0].log10_t);
    }
});
