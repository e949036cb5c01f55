//! One `kappa` call (value and partials) of each opacity at envelope points.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use kelvin_api::{Composition, Opacity};
use kelvin_kap::{Cr16Opacity, Cr16Options, Freedman08, Freedman14, FreedmanZScaling, OpalGs98};

fn bench(c: &mut Criterion) {
    let comp = Composition::cr16();
    let cr16 = Cr16Opacity::new(Cr16Options::default()).unwrap();
    let f08 = Freedman08::new(FreedmanZScaling::default()).unwrap();
    let f14 = Freedman14::default();
    let opal = OpalGs98::new().unwrap();
    // T = 2000 K, rho = 1e-4 g/cm3 (low-T table only).
    let (lr, lt) = (1.0e-4f64.ln(), 2000.0f64.ln());
    c.bench_function("mesa_r7623 T=2000K rho=1e-4", |b| {
        b.iter(|| {
            cr16.kappa(black_box(&comp), black_box(lr), black_box(lt))
                .unwrap()
        })
    });
    // In the blend (log T = 3.84), rho = 1e-6.
    let (lr_b, lt_b) = (1.0e-6f64.ln(), 3.84 * std::f64::consts::LN_10);
    c.bench_function("mesa_r7623 logT=3.84 rho=1e-6 (blend)", |b| {
        b.iter(|| {
            cr16.kappa(black_box(&comp), black_box(lr_b), black_box(lt_b))
                .unwrap()
        })
    });
    // Deep envelope: T = 2e4 K, rho = 0.1 (OPAL high-R continuation).
    let (lr_d, lt_d) = (0.1f64.ln(), 2.0e4f64.ln());
    c.bench_function("mesa_r7623 T=2e4K rho=0.1 (extension)", |b| {
        b.iter(|| {
            cr16.kappa(black_box(&comp), black_box(lr_d), black_box(lt_d))
                .unwrap()
        })
    });
    c.bench_function("freedman08 T=2000K rho=1e-4", |b| {
        b.iter(|| {
            f08.kappa(black_box(&comp), black_box(lr), black_box(lt))
                .unwrap()
        })
    });
    c.bench_function("freedman14 T=2000K rho=1e-4", |b| {
        b.iter(|| {
            f14.kappa(black_box(&comp), black_box(lr), black_box(lt))
                .unwrap()
        })
    });
    let (lr_o, lt_o) = (1.0e-6f64.ln(), 1.0e4f64.ln());
    c.bench_function("opal_gs98 uncached T=1e4K rho=1e-6", |b| {
        b.iter(|| {
            opal.kappa(black_box(&comp), black_box(lr_o), black_box(lt_o))
                .unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
