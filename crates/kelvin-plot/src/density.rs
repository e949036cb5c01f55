//! 2-D weighted density images (binned, optionally Gaussian-smoothed: a KDE on a grid)
//! drawn as filled cells with a colour bar, with optional overlay series.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::{check_range, AxisCoord, Skips};
use crate::error::PlotError;
use crate::histogram::{bin_index, check_bins, edges, sample_weights};
use crate::line::{draw_prepared, figure_name, prepare_series, PreparedSeries, Series};
use crate::render::{
    build_chart, color, draw_legend, render_both, titled, AxesOpts, DrawFail, Figure, LegendEntry,
};
use crate::style::{palette_color, viridis, AxisSpec, LegendPosition, Scale, DEFAULT_SIZE_PX};
use crate::summary::{PlotSummary, SkippedPoints};

/// Gaussian kernel half-width in units of sigma (weights beyond are dropped).
const KERNEL_HALF_WIDTH_SIGMA: f64 = 4.0;

/// A 2-D density figure.
#[derive(Debug, Clone, PartialEq)]
pub struct DensityFigure {
    /// Title (may be empty).
    pub title: String,
    /// x axis: label, scale (bins are equal in x or log10 x) and optional range.
    pub x_axis: AxisSpec,
    /// y axis, likewise.
    pub y_axis: AxisSpec,
    /// Sample x values.
    pub x: Vec<f64>,
    /// Sample y values (same length).
    pub y: Vec<f64>,
    /// Sample weights (finite, >= 0; same length); `None` = 1 each.
    pub weights: Option<Vec<f64>>,
    /// Number of cells along x and y.
    pub bins: (usize, usize),
    /// Gaussian smoothing sigma in cell widths (0 = plain 2-D histogram).
    pub smoothing_bins: f64,
    /// Colour-bar label.
    pub colorbar_label: String,
    /// Series drawn on top (e.g. CR16 points or a radius-gap line); points outside the
    /// image range are skipped and counted.
    pub overlay: Vec<Series>,
    /// Legend placement for the overlay.
    pub legend: LegendPosition,
    /// Image size.
    pub size_px: (u32, u32),
}

impl DensityFigure {
    /// A figure with 40×40 cells, 1-cell smoothing, no overlay, default size plus room
    /// for the colour bar.
    pub fn new(
        title: impl Into<String>,
        x_axis: AxisSpec,
        y_axis: AxisSpec,
        x: Vec<f64>,
        y: Vec<f64>,
        weights: Option<Vec<f64>>,
    ) -> Self {
        Self {
            title: title.into(),
            x_axis,
            y_axis,
            x,
            y,
            weights,
            bins: (40, 40),
            smoothing_bins: 1.0,
            colorbar_label: "weight fraction per cell".into(),
            overlay: vec![],
            legend: LegendPosition::UpperRight,
            size_px: (DEFAULT_SIZE_PX.0 + 120, DEFAULT_SIZE_PX.1),
        }
    }
}

/// A binned (and possibly smoothed) 2-D density.
#[derive(Debug, Clone, PartialEq)]
pub struct DensityGrid {
    /// Cell edges along x (`nx + 1`).
    pub x_edges: Vec<f64>,
    /// Cell edges along y (`ny + 1`).
    pub y_edges: Vec<f64>,
    /// Cell values, row-major by y: `values[iy * nx + ix]`. Each is the fraction of the
    /// total binned weight in that cell (after smoothing, whose kernel is normalised;
    /// weight smoothed past the grid edge is dropped, so the sum can be < 1).
    pub values: Vec<f64>,
    /// Sum of the binned weights (before normalisation).
    pub binned_weight: f64,
    /// Skipped samples.
    pub skipped: SkippedPoints,
}

impl DensityGrid {
    /// Number of cells along x.
    pub fn nx(&self) -> usize {
        self.x_edges.len().saturating_sub(1)
    }
    /// Number of cells along y.
    pub fn ny(&self) -> usize {
        self.y_edges.len().saturating_sub(1)
    }
    /// Value of cell (ix, iy), `None` outside the grid.
    pub fn value(&self, ix: usize, iy: usize) -> Option<f64> {
        (ix < self.nx() && iy < self.ny())
            .then(|| self.values.get(iy * self.nx() + ix).copied())
            .flatten()
    }
    /// Largest cell value (0 for an all-zero grid).
    pub fn max_value(&self) -> f64 {
        self.values.iter().copied().fold(0.0, f64::max)
    }
}

fn data_range(scale: Scale, v: &[f64], w: &[f64]) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (&a, &wi) in v.iter().zip(w) {
        if a.is_finite() && wi.is_finite() && (scale == Scale::Linear || a > 0.0) {
            lo = lo.min(a);
            hi = hi.max(a);
        }
    }
    if !lo.is_finite() {
        return None;
    }
    if lo == hi {
        return Some(match scale {
            Scale::Linear => (lo - 0.5, hi + 0.5),
            Scale::Log10 => (lo / 2.0, hi * 2.0),
        });
    }
    Some((lo, hi))
}

/// Normalised 1-D Gaussian kernel with sigma `s` cells.
fn kernel(s: f64) -> Vec<f64> {
    let h = (KERNEL_HALF_WIDTH_SIGMA * s).ceil() as i64;
    let mut k: Vec<f64> = (-h..=h)
        .map(|i| (-0.5 * (i as f64 / s).powi(2)).exp())
        .collect();
    let sum: f64 = k.iter().sum();
    for v in &mut k {
        *v /= sum;
    }
    k
}

/// Separable convolution of a row-major `nx`×`ny` grid with a Gaussian (zero outside).
fn smooth(values: &[f64], nx: usize, ny: usize, s: f64) -> Vec<f64> {
    let k = kernel(s);
    let h = (k.len() / 2) as i64;
    let mut tmp = vec![0.0; values.len()];
    for iy in 0..ny {
        for ix in 0..nx {
            let mut acc = 0.0;
            for (j, kv) in k.iter().enumerate() {
                let sx = ix as i64 + j as i64 - h;
                if (0..nx as i64).contains(&sx) {
                    acc += kv * values[iy * nx + sx as usize];
                }
            }
            tmp[iy * nx + ix] = acc;
        }
    }
    let mut out = vec![0.0; values.len()];
    for iy in 0..ny {
        for ix in 0..nx {
            let mut acc = 0.0;
            for (j, kv) in k.iter().enumerate() {
                let sy = iy as i64 + j as i64 - h;
                if (0..ny as i64).contains(&sy) {
                    acc += kv * tmp[sy as usize * nx + ix];
                }
            }
            out[iy * nx + ix] = acc;
        }
    }
    out
}

/// Bin (and smooth) the samples of a [`DensityFigure`].
///
/// A sample is skipped and counted if x, y or its weight is non-finite, if x or y is <= 0
/// on a log axis, or if it lies outside a fixed axis range.
///
/// # Errors
/// [`PlotError::EmptySeries`], [`PlotError::LengthMismatch`],
/// [`PlotError::NegativeWeight`], [`PlotError::InvalidBinCount`],
/// [`PlotError::InvalidSmoothing`], [`PlotError::InvalidAxisRange`],
/// [`PlotError::NoPlottablePoints`].
pub fn density_grid(spec: &DensityFigure) -> Result<DensityGrid, PlotError> {
    let figure = if spec.title.is_empty() {
        "density".to_string()
    } else {
        spec.title.clone()
    };
    grid_named(&figure, spec)
}

fn grid_named(figure: &str, spec: &DensityFigure) -> Result<DensityGrid, PlotError> {
    const LABEL: &str = "density";
    check_bins(figure, spec.bins.0)?;
    check_bins(figure, spec.bins.1)?;
    if !(spec.smoothing_bins.is_finite() && spec.smoothing_bins >= 0.0) {
        return Err(PlotError::InvalidSmoothing {
            figure: figure.to_string(),
            sigma_bins: spec.smoothing_bins,
        });
    }
    let w = sample_weights(figure, LABEL, spec.x.len(), spec.weights.as_deref())?;
    if spec.y.len() != spec.x.len() {
        return Err(PlotError::LengthMismatch {
            figure: figure.to_string(),
            series: LABEL.into(),
            what: "y",
            expected: spec.x.len(),
            found: spec.y.len(),
        });
    }
    let xr = check_range(figure, &spec.x_axis)?;
    let yr = check_range(figure, &spec.y_axis)?;
    // Auto ranges use only samples drawable on both axes.
    let both_ok: Vec<f64> = spec
        .x
        .iter()
        .zip(&spec.y)
        .zip(&w)
        .map(|((&x, &y), &wi)| {
            let okx = x.is_finite() && (spec.x_axis.scale == Scale::Linear || x > 0.0);
            let oky = y.is_finite() && (spec.y_axis.scale == Scale::Linear || y > 0.0);
            if okx && oky && wi.is_finite() {
                wi
            } else {
                f64::NAN
            }
        })
        .collect();
    let xr = xr.or_else(|| data_range(spec.x_axis.scale, &spec.x, &both_ok));
    let yr = yr.or_else(|| data_range(spec.y_axis.scale, &spec.y, &both_ok));
    let (nx, ny) = spec.bins;
    let mut sums = vec![0.0; nx * ny];
    let mut skips = Skips::default();
    for ((&x, &y), &wi) in spec.x.iter().zip(&spec.y).zip(&w) {
        if !x.is_finite() || !y.is_finite() || !wi.is_finite() {
            skips.non_finite += 1;
            continue;
        }
        if (spec.x_axis.scale == Scale::Log10 && x <= 0.0)
            || (spec.y_axis.scale == Scale::Log10 && y <= 0.0)
        {
            skips.non_positive_on_log += 1;
            continue;
        }
        let cell = match (xr, yr) {
            (Some((x0, x1)), Some((y0, y1))) => bin_index(spec.x_axis.scale, x0, x1, nx, x)
                .zip(bin_index(spec.y_axis.scale, y0, y1, ny, y)),
            _ => None,
        };
        match cell {
            Some((ix, iy)) => sums[iy * nx + ix] += wi,
            None => skips.outside_range += 1,
        }
    }
    let (Some((x0, x1)), Some((y0, y1))) = (xr, yr) else {
        return Err(no_points(figure, LABEL, skips));
    };
    if skips.total() == spec.x.len() {
        return Err(no_points(figure, LABEL, skips));
    }
    let total: f64 = sums.iter().sum();
    let mut values: Vec<f64> = if total > 0.0 {
        sums.iter().map(|s| s / total).collect()
    } else {
        sums
    };
    if spec.smoothing_bins > 0.0 {
        values = smooth(&values, nx, ny, spec.smoothing_bins);
    }
    Ok(DensityGrid {
        x_edges: edges(spec.x_axis.scale, x0, x1, nx),
        y_edges: edges(spec.y_axis.scale, y0, y1, ny),
        values,
        binned_weight: total,
        skipped: SkippedPoints::new(LABEL, skips),
    })
}

fn no_points(figure: &str, label: &str, s: Skips) -> PlotError {
    PlotError::NoPlottablePoints {
        figure: figure.to_string(),
        series: label.to_string(),
        non_finite: s.non_finite,
        non_positive_on_log: s.non_positive_on_log,
        outside_range: s.outside_range,
    }
}

struct PreparedDensity {
    title: String,
    grid: DensityGrid,
    x: AxisCoord,
    y: AxisCoord,
    x_label: String,
    y_label: String,
    colorbar_label: String,
    overlay: Vec<PreparedSeries>,
    legend: LegendPosition,
}

/// Width of the colour-bar strip (bar, ticks and label) in px.
const COLORBAR_AREA_PX: i32 = 150;
/// Number of colour steps in the bar.
const COLORBAR_STEPS: usize = 100;

impl Figure for PreparedDensity {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawFail> {
        let body = titled(root, &self.title)?;
        let (w, _) = body.dim_in_pixel();
        let (main, bar) = body.split_horizontally(w as i32 - COLORBAR_AREA_PX);
        let mut chart = build_chart(
            &main,
            self.x,
            self.y,
            &AxesOpts {
                x_label: Some(&self.x_label),
                x_tick_labels: true,
                x_ticks: true,
                y_label: &self.y_label,
                y_label_area_px: 90,
            },
        )?;
        let vmax = self.grid.max_value();
        let (nx, ny) = (self.grid.nx(), self.grid.ny());
        let g = &self.grid;
        chart.draw_series((0..ny).flat_map(|iy| {
            (0..nx).filter_map(move |ix| {
                let v = g.value(ix, iy).unwrap_or(0.0);
                (v > 0.0 && vmax > 0.0).then(|| {
                    Rectangle::new(
                        [
                            (g.x_edges[ix], g.y_edges[iy]),
                            (g.x_edges[ix + 1], g.y_edges[iy + 1]),
                        ],
                        color(viridis(v / vmax)).filled(),
                    )
                })
            })
        }))?;
        draw_prepared(&mut chart, &self.overlay)?;
        let entries: Vec<LegendEntry> = self
            .overlay
            .iter()
            .filter_map(PreparedSeries::legend_entry)
            .collect();
        draw_legend(&chart, &entries, self.legend)?;

        // Colour bar.
        let top = if vmax > 0.0 { vmax } else { 1.0 };
        let bx = AxisCoord {
            lo: 0.0,
            hi: 1.0,
            scale: Scale::Linear,
        };
        let by = AxisCoord {
            lo: 0.0,
            hi: top,
            scale: Scale::Linear,
        };
        let mut cb = build_chart(
            &bar,
            bx,
            by,
            &AxesOpts {
                x_label: Some(""),
                x_tick_labels: false,
                x_ticks: false,
                y_label: &self.colorbar_label,
                y_label_area_px: 100,
            },
        )?;
        cb.draw_series((0..COLORBAR_STEPS).map(|i| {
            let f0 = i as f64 / COLORBAR_STEPS as f64;
            let f1 = (i + 1) as f64 / COLORBAR_STEPS as f64;
            Rectangle::new(
                [(0.0, f0 * top), (1.0, f1 * top)],
                color(viridis(0.5 * (f0 + f1))).filled(),
            )
        }))?;
        Ok(())
    }
}

/// Render a [`DensityFigure`] to `<path_stem>.svg` and `<path_stem>.png`: cells coloured
/// by value (viridis, linear from 0 to the maximum; empty cells left white), a colour
/// bar, and the overlay series on top. The summary lists the density samples first
/// (label `"density"`), then each overlay series.
///
/// # Errors
/// Those of [`density_grid`], the overlay errors of [`crate::plot_lines`],
/// [`PlotError::InvalidSize`] and the write errors naming the file.
pub fn plot_density(spec: &DensityFigure, path_stem: &Path) -> Result<PlotSummary, PlotError> {
    let figure = figure_name(&spec.title, path_stem);
    let grid = grid_named(&figure, spec)?;
    let (nx, ny) = (grid.nx(), grid.ny());
    let x = AxisCoord {
        lo: grid.x_edges[0],
        hi: grid.x_edges[nx],
        scale: spec.x_axis.scale,
    };
    let y = AxisCoord {
        lo: grid.y_edges[0],
        hi: grid.y_edges[ny],
        scale: spec.y_axis.scale,
    };
    let mut skipped = vec![grid.skipped.clone()];
    let mut overlay = vec![];
    for (i, s) in spec.overlay.iter().enumerate() {
        let (ps, sk) = prepare_series(
            &figure,
            s,
            &spec.x_axis,
            Some((x.lo, x.hi)),
            &spec.y_axis,
            Some((y.lo, y.hi)),
            // Bright palette colours stand out on viridis.
            palette_color(i + 1),
        )?;
        skipped.push(SkippedPoints::new(&s.label, sk));
        overlay.push(ps);
    }
    let prepared = PreparedDensity {
        title: spec.title.clone(),
        grid,
        x,
        y,
        x_label: spec.x_axis.label.clone(),
        y_label: spec.y_axis.label.clone(),
        colorbar_label: spec.colorbar_label.clone(),
        overlay,
        legend: spec.legend,
    };
    let files = render_both(&prepared, &figure, path_stem, spec.size_px)?;
    Ok(PlotSummary { files, skipped })
}
