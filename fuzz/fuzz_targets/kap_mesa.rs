//! The MESA kap "form 1" table parser (`kelvin_kap::parse_mesa_kap`), as used for
//! `lowT_Freedman11_z0.02.data` by `kelvin_kap::Freedman08`.
//!
//! Input: the text of a table. Checks that parsing never panics; that an accepted table has
//! strictly increasing axes of at least two points and finite log κ at every node; and that
//! the table, used as the Freedman opacity, evaluates at its nodes, cell centres and just
//! outside its edges to a finite state or a typed error.
#![no_main]

use kelvin_api::Composition;
use kelvin_fuzz::{check_opacity, check_table_eval, probe_indices, probe_points};
use kelvin_kap::{parse_mesa_kap, Freedman08, FreedmanZScaling};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = kelvin_fuzz::text(data) else {
        return;
    };
    let t = match parse_mesa_kap("fuzz", text) {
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
            assert!(t.node(i, j).is_finite(), "non-finite node ({i}, {j})");
        }
    }
    let _ = (t.name(), t.header_x(), t.header_z());
    let pts = probe_points(&t);
    check_table_eval(&t, &pts);
    let comp = Composition {
        x: 0.72,
        y: 0.25,
        z: 0.03,
    };
    for scaling in [
        FreedmanZScaling::Unscaled,
        FreedmanZScaling::Freedman14MesaLabels,
    ] {
        check_opacity(&Freedman08::from_table(t.clone(), scaling), &comp, &pts);
    }
});
