//! Probes the SCvH95 EOS near its edges (development aid): s(T) along an isobar and the
//! Newton iteration on the adiabat.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use kelvin_api::{Composition, Eos};
use kelvin_eos::{s_cgs_from_kb_per_baryon, s_kb_per_baryon, Scvh95};
use std::f64::consts::LN_10;

fn main() {
    let e = Scvh95::new().unwrap();
    let c = Composition {
        x: 0.72,
        y: 0.25,
        z: 0.03,
    };
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let ln_p = args[0];
    let s_kb = args[1];
    let s = s_cgs_from_kb_per_baryon(s_kb);
    for k in 0..=60 {
        let lt = 2.0 + 0.05 * k as f64;
        match e.eval_pt(&c, ln_p, lt * LN_10) {
            Ok(st) => println!(
                "logT {lt:.3} s {:.4} ds/dlnT {:.4e} frac {:.3} gad {:.4}",
                s_kb_per_baryon(st.s.val),
                s_kb_per_baryon(st.s.d_ln_t),
                st.frac_table,
                st.grad_ad.val
            ),
            Err(er) => println!("logT {lt:.3} err {er}"),
        }
    }
    let mut ln_t = args.get(2).copied().unwrap_or(3.0) * LN_10;
    for it in 0..40 {
        let st = e.eval_pt(&c, ln_p, ln_t).unwrap();
        let f = st.s.val - s;
        let step = (-f / st.s.d_ln_t).clamp(-0.5, 0.5);
        println!(
            "it {it} logT {:.6} ds {:.4e} step {step:.3e}",
            ln_t / LN_10,
            s_kb_per_baryon(f)
        );
        if step.abs() < 1e-9 {
            break;
        }
        ln_t += step;
    }
}
