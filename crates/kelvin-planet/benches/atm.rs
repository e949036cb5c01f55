//! Criterion benchmark: one fixed-τ boundary evaluation (Guillot 2010 T(τ), ideal-gas EOS,
//! Rogers & Seager 2010 power-law κ), from a cold start and from the previous solution.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

#[path = "../tests/common/mod.rs"]
mod common;

use common::{IdealGas, PowerLawKappa};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use kelvin_api::constants::{M_EARTH_CGS, R_EARTH_CGS};
use kelvin_api::Composition;
use kelvin_planet::atm::{temperature, AtmInput, Guillot10, Guillot10Params};

fn bench(c: &mut Criterion) {
    let atm = Guillot10::new(Guillot10Params::default()).unwrap();
    let eos = IdealGas { mu: 2.35 };
    let kap = PowerLawKappa::rogers_seager10(2.35);
    let input = AtmInput {
        l_erg_s: 3e24,
        r_cm: 2.5 * R_EARTH_CGS,
        m_g: 8.0 * M_EARTH_CGS,
        t_eq_k: 900.0,
        composition: Composition::cr16(),
    };
    let prev = atm.boundary(&input, &eos, &kap).unwrap();
    c.bench_function("guillot10 boundary (cold start)", |b| {
        b.iter(|| atm.boundary(black_box(&input), &eos, &kap).unwrap())
    });
    let mut near = input;
    near.l_erg_s *= 1.01;
    c.bench_function("guillot10 boundary (warm start, L +1%)", |b| {
        b.iter(|| {
            atm.boundary_from(black_box(&near), &eos, &kap, Some((prev.ln_p, prev.ln_t)))
                .unwrap()
        })
    });
    c.bench_function("guillot10 T(tau)", |b| {
        b.iter(|| temperature(black_box(2.0 / 3.0), black_box(0.4), 500.0, 900.0).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
