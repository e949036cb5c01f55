//! The raw Freedman et al. (2008) mean-opacity table parser
//! (`kelvin_kap::parse_freedman08_raw`, CDS byte-by-byte layout of `datafile1.txt`).
//!
//! Input: the text of the file. Checks that parsing never panics and that every accepted row
//! holds five positive finite numbers.
#![no_main]

use kelvin_kap::parse_freedman08_raw;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = kelvin_fuzz::text(data) else {
        return;
    };
    let pts = match parse_freedman08_raw("fuzz", text) {
        Ok(p) => p,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    assert!(!pts.is_empty());
    for p in &pts {
        for v in [
            p.t_k,
            p.p_dyn_cm2,
            p.rho_g_cm3,
            p.kappa_ross_cm2_g,
            p.kappa_planck_cm2_g,
        ] {
            assert!(v.is_finite() && v > 0.0, "row {p:?}");
        }
    }
});
