//! The engine alone: a 10 Gyr track with mass loss (5 M⊕, f_env = 2 %, 0.1 AU) with the
//! stand-in physics of `kelvin_engine::testing`. Tracks with kelvin's physics, as
//! `kelvin evolve` runs them, are benchmarked by the facade (`crates/kelvin/benches/evolve.rs`).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    missing_docs
)]

use criterion::{criterion_group, criterion_main, Criterion};
use kelvin_engine::*;

fn bench_track(c: &mut Criterion) {
    let spec = PlanetSpec::default(); // 5 M⊕, f_env 0.02, 0.1 AU, mass loss on, 10 Gyr
    let phys = kelvin_engine::testing::standin_physics();
    let controls = Controls::default();
    let s = evolve(&spec, &phys, &controls, &mut NullObserver).unwrap();
    eprintln!(
        "track: stop {:?}, {} steps, {} retries, {} Newton iterations ({:.2}/step), \
         mass lost {:.3e} g, s0 {:.3}",
        s.stop,
        s.steps,
        s.retries,
        s.newton_iterations,
        s.newton_iterations as f64 / s.steps.max(1) as f64,
        s.mass_lost_g,
        s.initial_entropy_kb
    );
    let mut g = c.benchmark_group("track");
    g.sample_size(10);
    g.bench_function("5mearth_2pct_0p1au_10gyr", |b| {
        b.iter(|| evolve(&spec, &phys, &controls, &mut NullObserver).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench_track);
criterion_main!(benches);
