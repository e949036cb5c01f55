//! Wall time of rendering figures (SVG + PNG written to the system temp dir).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use kelvin_plot::*;

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("kelvin-plot-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let x: Vec<f64> = (0..200).map(|i| 10f64.powf(f64::from(i) / 100.0)).collect();
    let series: Vec<Series> = (0..5)
        .map(|k| {
            let y = x
                .iter()
                .map(|m| (1.0 + f64::from(k)) * m.powf(0.25))
                .collect();
            Series::line(format!("curve {k}"), x.clone(), y)
        })
        .collect();
    let fig = LineFigure::new(
        "bench",
        AxisSpec::log10("M [M⊕]"),
        Panel::new(AxisSpec::linear("R [R⊕]"), series),
    );
    let stem = dir.join("lines");
    c.bench_function("plot_lines 5x200 pts (svg+png 900x650)", |b| {
        b.iter(|| plot_lines(&fig, &stem).unwrap())
    });

    let n = 20_000usize;
    let m: Vec<f64> = (0..n)
        .map(|i| 1.0 + 29.0 * ((i * 7919) % n) as f64 / n as f64)
        .collect();
    let r: Vec<f64> = (0..n)
        .map(|i| 1.0 + 4.0 * ((i * 104_729) % n) as f64 / n as f64)
        .collect();
    let mut d = DensityFigure::new(
        "bench",
        AxisSpec::log10("M"),
        AxisSpec::log10("R"),
        m,
        r,
        None,
    );
    d.bins = (60, 60);
    let stem = dir.join("density");
    c.bench_function("plot_density 20k samples 60x60 sigma=1 (svg+png)", |b| {
        b.iter(|| plot_density(&d, &stem).unwrap())
    });
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
