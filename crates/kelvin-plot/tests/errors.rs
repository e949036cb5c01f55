#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Bad input gives typed errors (never a panic, never a file), and the binning follows its
//! definition on hand-countable data.

use std::fs;
use std::path::{Path, PathBuf};

use kelvin_plot::*;

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("kelvin-plot-errors")
        .join(name);
    fs::create_dir_all(&d).unwrap();
    d
}

fn one_series(s: Series) -> LineFigure {
    LineFigure::new(
        "bad",
        AxisSpec::linear("x [cm]"),
        Panel::new(AxisSpec::linear("y [g]"), vec![s]),
    )
}

#[test]
fn empty_series_is_typed_error_and_writes_nothing() {
    let stem = out_dir("empty").join("fig");
    let e = plot_lines(
        &one_series(Series::line("empty one", vec![], vec![])),
        &stem,
    )
    .unwrap_err();
    match e {
        PlotError::EmptySeries { figure, series } => {
            assert_eq!(figure, "bad");
            assert_eq!(series, "empty one");
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(!stem.with_extension("svg").exists());
    assert!(!stem.with_extension("png").exists());
}

#[test]
fn nan_only_series_is_typed_error() {
    let stem = out_dir("nan").join("fig");
    let s = Series::line(
        "all nan",
        vec![f64::NAN, 1.0, f64::INFINITY],
        vec![1.0, f64::NAN, 2.0],
    );
    match plot_lines(&one_series(s), &stem).unwrap_err() {
        PlotError::NoPlottablePoints {
            series, non_finite, ..
        } => {
            assert_eq!(series, "all nan");
            assert_eq!(non_finite, 3);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn non_positive_on_log_axis_only_is_typed_error() {
    let stem = out_dir("logneg").join("fig");
    let fig = LineFigure::new(
        "log",
        AxisSpec::log10("M [g]"),
        Panel::new(
            AxisSpec::linear("R [cm]"),
            vec![Series::line("neg", vec![0.0, -1.0], vec![1.0, 2.0])],
        ),
    );
    match plot_lines(&fig, &stem).unwrap_err() {
        PlotError::NoPlottablePoints {
            non_positive_on_log,
            ..
        } => assert_eq!(non_positive_on_log, 2),
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn length_mismatch_and_no_series() {
    let stem = out_dir("len").join("fig");
    match plot_lines(
        &one_series(Series::line("s", vec![1.0, 2.0], vec![1.0])),
        &stem,
    )
    .unwrap_err()
    {
        PlotError::LengthMismatch {
            expected, found, ..
        } => assert_eq!((expected, found), (2, 1)),
        other => panic!("unexpected {other:?}"),
    }
    let mut fig = one_series(Series::line("s", vec![1.0], vec![1.0]));
    fig.panels[0].series.clear();
    assert!(matches!(
        plot_lines(&fig, &stem),
        Err(PlotError::NoSeries { .. })
    ));
}

#[test]
fn invalid_ranges_sizes_and_bins() {
    let stem = out_dir("ranges").join("fig");
    let mut fig = one_series(Series::line("s", vec![1.0, 2.0], vec![1.0, 2.0]));
    fig.x_axis = AxisSpec::log10("x [cm]").with_range(0.0, 10.0);
    assert!(
        matches!(plot_lines(&fig, &stem), Err(PlotError::InvalidAxisRange { min, .. }) if min == 0.0)
    );
    fig.x_axis = AxisSpec::linear("x [cm]").with_range(3.0, 1.0);
    assert!(matches!(
        plot_lines(&fig, &stem),
        Err(PlotError::InvalidAxisRange { .. })
    ));
    fig.x_axis = AxisSpec::linear("x [cm]");
    fig.size_px = (10, 10);
    assert!(matches!(
        plot_lines(&fig, &stem),
        Err(PlotError::InvalidSize { width_px: 10, .. })
    ));

    let bins = Bins {
        count: 0,
        scale: Scale::Linear,
        range: None,
    };
    assert!(matches!(
        histogram("h", &[1.0], None, &bins, Normalization::Counts),
        Err(PlotError::InvalidBinCount { count: 0, .. })
    ));
    let bins = Bins {
        count: 4,
        scale: Scale::Linear,
        range: None,
    };
    assert!(matches!(
        histogram(
            "h",
            &[1.0, 2.0],
            Some(&[1.0, -0.5]),
            &bins,
            Normalization::Counts
        ),
        Err(PlotError::NegativeWeight { index: 1, .. })
    ));
    assert!(matches!(
        histogram("h", &[], None, &bins, Normalization::Counts),
        Err(PlotError::EmptySeries { .. })
    ));
    assert!(matches!(
        histogram(
            "h",
            &[f64::NAN, f64::NAN],
            None,
            &bins,
            Normalization::Counts
        ),
        Err(PlotError::NoPlottablePoints { non_finite: 2, .. })
    ));
    let mut d = DensityFigure::new(
        "d",
        AxisSpec::linear("x"),
        AxisSpec::linear("y"),
        vec![1.0],
        vec![1.0],
        None,
    );
    d.smoothing_bins = -1.0;
    assert!(matches!(
        density_grid(&d),
        Err(PlotError::InvalidSmoothing { .. })
    ));
    d.smoothing_bins = 0.0;
    d.y = vec![1.0, 2.0];
    assert!(matches!(
        density_grid(&d),
        Err(PlotError::LengthMismatch { what: "y", .. })
    ));
}

#[test]
fn comparison_errors() {
    let stem = out_dir("cmp").join("fig");
    let fig = ComparisonFigure::new(
        "c",
        "R [R⊕]",
        Scale::Linear,
        AxisSpec::linear("M [M⊕]"),
        vec![],
    );
    assert!(matches!(
        plot_comparison(&fig, &stem),
        Err(PlotError::EmptySeries { .. })
    ));
    let pts = vec![ComparisonPoint {
        group: "g".into(),
        reference: f64::NAN,
        model: 1.0,
        x: 1.0,
    }];
    let fig = ComparisonFigure::new(
        "c",
        "R [R⊕]",
        Scale::Linear,
        AxisSpec::linear("M [M⊕]"),
        pts,
    );
    assert!(matches!(
        plot_comparison(&fig, &stem),
        Err(PlotError::NoPlottablePoints { non_finite: 1, .. })
    ));
}

#[test]
fn unwritable_path_names_the_file() {
    let dir = out_dir("unwritable");
    // A regular file used as a directory: fails even for root.
    let blocker = dir.join("blocker");
    fs::write(&blocker, b"not a directory").unwrap();
    let stem = blocker.join("fig");
    let fig = one_series(Series::line("s", vec![1.0, 2.0], vec![1.0, 2.0]));
    match plot_lines(&fig, &stem).unwrap_err() {
        PlotError::Io { path, .. } => assert_eq!(path, blocker.join("fig.svg")),
        other => panic!("unexpected {other:?}"),
    }
    assert!(matches!(
        plot_lines(&fig, Path::new("")),
        Err(PlotError::InvalidPathStem { .. })
    ));
}

/// Bins by definition: 4 equal bins on [0, 4]; the value 4 (upper edge) goes into the
/// last bin; 5 is outside; NaN is non-finite. Counts by hand: [2, 1, 0, 2(+weights)].
#[test]
fn histogram_counts_follow_definition() {
    let values = [0.0, 0.5, 1.0, 3.5, 4.0, 5.0, f64::NAN];
    let weights = [1.0, 1.0, 2.0, 1.0, 3.0, 1.0, 1.0];
    let bins = Bins {
        count: 4,
        scale: Scale::Linear,
        range: Some((0.0, 4.0)),
    };
    let h = histogram("h", &values, Some(&weights), &bins, Normalization::Counts).unwrap();
    assert_eq!(h.edges, vec![0.0, 1.0, 2.0, 3.0, 4.0]);
    assert_eq!(h.heights, vec![2.0, 2.0, 0.0, 4.0]);
    assert_eq!(h.binned_weight, 8.0);
    assert_eq!(h.skipped.outside_range, 1);
    assert_eq!(h.skipped.non_finite, 1);
    let d = histogram("h", &values, Some(&weights), &bins, Normalization::Density).unwrap();
    // Density integrates to 1 over x: sum(height * width) = 1 (width 1 here).
    let integral: f64 = d.heights.iter().sum();
    assert!((integral - 1.0).abs() < 1e-12, "{integral}");
    // Log bins: 2 decades in 2 bins -> edges 1, 10, 100; density per dex.
    let lb = Bins {
        count: 2,
        scale: Scale::Log10,
        range: Some((1.0, 100.0)),
    };
    let l = histogram(
        "l",
        &[2.0, 20.0, 30.0, 0.0],
        None,
        &lb,
        Normalization::Density,
    )
    .unwrap();
    assert!((l.edges[1] - 10.0).abs() < 1e-12);
    assert_eq!(l.skipped.non_positive_on_log, 1);
    assert!((l.heights[0] - 1.0 / 3.0).abs() < 1e-12 && (l.heights[1] - 2.0 / 3.0).abs() < 1e-12);
}

/// Unsmoothed density grid = weight fractions per cell; smoothing keeps the total when
/// the mass is far from the edges (normalised kernel).
#[test]
fn density_grid_fractions_and_smoothing_conserve_weight() {
    let mut d = DensityFigure::new(
        "d",
        AxisSpec::linear("x").with_range(0.0, 10.0),
        AxisSpec::linear("y").with_range(0.0, 10.0),
        vec![5.5, 5.5, 2.5],
        vec![5.5, 5.5, 7.5],
        Some(vec![1.0, 2.0, 1.0]),
    );
    d.bins = (10, 10);
    d.smoothing_bins = 0.0;
    let g = density_grid(&d).unwrap();
    assert_eq!(g.value(5, 5), Some(0.75));
    assert_eq!(g.value(2, 7), Some(0.25));
    assert_eq!(g.value(10, 0), None);
    d.bins = (40, 40);
    d.smoothing_bins = 1.5;
    let s = density_grid(&d).unwrap();
    let total: f64 = s.values.iter().sum();
    assert!((total - 1.0).abs() < 1e-9, "{total}");
    assert!(s.max_value() < 0.75);
}
