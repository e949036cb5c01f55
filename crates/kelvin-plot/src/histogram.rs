//! Weighted 1-D histograms (linear or log10 bins), several series overlaid as step lines.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::{axis_coord, check_range, check_range_parts, AxisCoord, Skips};
use crate::error::PlotError;
use crate::line::figure_name;
use crate::render::{
    build_chart, draw_legend, draw_segments, render_both, titled, AxesOpts, DrawFail, Figure,
    LegendEntry, LegendGlyph,
};
use crate::style::{
    palette_color, AxisSpec, LegendPosition, LineStyle, Rgb, Scale, DEFAULT_SIZE_PX,
};
use crate::summary::{PlotSummary, SkippedPoints};

/// Largest accepted bin count (per axis).
pub const MAX_BINS: usize = 100_000;

/// Binning of one axis: `count` equal-width bins in x (linear) or in log10 x (log).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bins {
    /// Number of bins, 1..=[`MAX_BINS`].
    pub count: usize,
    /// Linear or log10 bin spacing (also the x-axis scale).
    pub scale: Scale,
    /// `(min, max)` of the binned range; `None` = min and max of the drawable data over
    /// all series. Values outside a fixed range are skipped and counted.
    pub range: Option<(f64, f64)>,
}

/// What a bin height means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Normalization {
    /// Sum of the weights in the bin.
    #[default]
    Counts,
    /// Sum of the weights in the bin / sum of all binned weights.
    Fraction,
    /// Fraction / bin width in the binning coordinate (x for linear bins, log10 x for log
    /// bins), so the histogram integrates to 1 over that coordinate.
    Density,
}

/// One histogram series.
#[derive(Debug, Clone, PartialEq)]
pub struct HistogramSeries {
    /// Legend text.
    pub label: String,
    /// Sample values.
    pub values: Vec<f64>,
    /// Weights (same length as `values`, finite and >= 0); `None` = all 1.
    pub weights: Option<Vec<f64>>,
    /// Colour; `None` = palette by position.
    pub color: Option<Rgb>,
    /// Line style of the step outline ([`LineStyle::None`] is drawn solid).
    pub line: LineStyle,
}

impl HistogramSeries {
    /// Unweighted, solid, palette-coloured series.
    pub fn new(label: impl Into<String>, values: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            values,
            weights: None,
            color: None,
            line: LineStyle::Solid,
        }
    }

    /// The same series with weights.
    pub fn with_weights(mut self, weights: Vec<f64>) -> Self {
        self.weights = Some(weights);
        self
    }
}

/// A histogram figure.
#[derive(Debug, Clone, PartialEq)]
pub struct HistogramFigure {
    /// Title (may be empty).
    pub title: String,
    /// x-axis label (quantity and unit).
    pub x_label: String,
    /// y axis (label, scale, optional range). On a log y axis empty bins leave gaps.
    pub y_axis: AxisSpec,
    /// Binning (shared by all series).
    pub bins: Bins,
    /// Meaning of the bin heights.
    pub normalization: Normalization,
    /// Series (at least one).
    pub series: Vec<HistogramSeries>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Image size.
    pub size_px: (u32, u32),
}

impl HistogramFigure {
    /// A figure with counts, legend upper right and the default size.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_axis: AxisSpec,
        bins: Bins,
        series: Vec<HistogramSeries>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_axis,
            bins,
            normalization: Normalization::Counts,
            series,
            legend: LegendPosition::UpperRight,
            size_px: DEFAULT_SIZE_PX,
        }
    }
}

/// A computed histogram.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// Bin edges (`count + 1` values, increasing).
    pub edges: Vec<f64>,
    /// Bin heights (`count` values) under the chosen [`Normalization`].
    pub heights: Vec<f64>,
    /// Sum of the weights that were binned.
    pub binned_weight: f64,
    /// Skipped samples (non-finite value or weight, value <= 0 for log bins, outside the
    /// range).
    pub skipped: SkippedPoints,
}

fn transform(scale: Scale, v: f64) -> f64 {
    match scale {
        Scale::Linear => v,
        Scale::Log10 => v.log10(),
    }
}

fn inverse(scale: Scale, t: f64) -> f64 {
    match scale {
        Scale::Linear => t,
        Scale::Log10 => 10f64.powf(t),
    }
}

pub(crate) fn check_bins(figure: &str, count: usize) -> Result<(), PlotError> {
    if count == 0 || count > MAX_BINS {
        return Err(PlotError::InvalidBinCount {
            figure: figure.to_string(),
            count,
            max: MAX_BINS,
        });
    }
    Ok(())
}

/// Check lengths, emptiness and weights of one sample; returns the weight of each value
/// (`None` where the sample is skipped, with the reason counted).
pub(crate) fn sample_weights(
    figure: &str,
    series: &str,
    values_len: usize,
    weights: Option<&[f64]>,
) -> Result<Vec<f64>, PlotError> {
    if values_len == 0 {
        return Err(PlotError::EmptySeries {
            figure: figure.to_string(),
            series: series.to_string(),
        });
    }
    match weights {
        None => Ok(vec![1.0; values_len]),
        Some(w) => {
            if w.len() != values_len {
                return Err(PlotError::LengthMismatch {
                    figure: figure.to_string(),
                    series: series.to_string(),
                    what: "weights",
                    expected: values_len,
                    found: w.len(),
                });
            }
            if let Some((index, &weight)) = w.iter().enumerate().find(|(_, v)| **v < 0.0) {
                return Err(PlotError::NegativeWeight {
                    figure: figure.to_string(),
                    series: series.to_string(),
                    index,
                    weight,
                });
            }
            Ok(w.to_vec())
        }
    }
}

/// Bin index of `v` in `[lo, hi]` split into `n` equal bins in the transformed coordinate
/// (`hi` itself goes into the last bin); `None` outside.
pub(crate) fn bin_index(scale: Scale, lo: f64, hi: f64, n: usize, v: f64) -> Option<usize> {
    if v < lo || v > hi {
        return None;
    }
    let (t0, t1) = (transform(scale, lo), transform(scale, hi));
    let f = (transform(scale, v) - t0) / (t1 - t0) * n as f64;
    Some((f.floor().max(0.0) as usize).min(n - 1))
}

/// Edges of `n` equal bins over `[lo, hi]` in the transformed coordinate.
pub(crate) fn edges(scale: Scale, lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (t0, t1) = (transform(scale, lo), transform(scale, hi));
    (0..=n)
        .map(|i| {
            if i == 0 {
                lo
            } else if i == n {
                hi
            } else {
                inverse(scale, t0 + (t1 - t0) * i as f64 / n as f64)
            }
        })
        .collect()
}

/// Drawable range `[min, max]` of samples (finite value and weight, > 0 for log); widened
/// to ±0.5 (linear) or ×/÷ 2 (log) when all samples are equal.
fn auto_range(scale: Scale, samples: &[(&[f64], Vec<f64>)]) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (vals, w) in samples {
        for (&v, &wi) in vals.iter().zip(w) {
            if v.is_finite() && wi.is_finite() && (scale == Scale::Linear || v > 0.0) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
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

#[allow(clippy::too_many_arguments)]
fn bin_one(
    figure: &str,
    label: &str,
    values: &[f64],
    weights: &[f64],
    scale: Scale,
    (lo, hi): (f64, f64),
    n: usize,
    norm: Normalization,
) -> Result<Histogram, PlotError> {
    let mut sums = vec![0.0; n];
    let mut skips = Skips::default();
    for (&v, &w) in values.iter().zip(weights) {
        if !v.is_finite() || !w.is_finite() {
            skips.non_finite += 1;
        } else if scale == Scale::Log10 && v <= 0.0 {
            skips.non_positive_on_log += 1;
        } else {
            match bin_index(scale, lo, hi, n, v) {
                Some(i) => sums[i] += w,
                None => skips.outside_range += 1,
            }
        }
    }
    if skips.total() == values.len() {
        return Err(PlotError::NoPlottablePoints {
            figure: figure.to_string(),
            series: label.to_string(),
            non_finite: skips.non_finite,
            non_positive_on_log: skips.non_positive_on_log,
            outside_range: skips.outside_range,
        });
    }
    let total: f64 = sums.iter().sum();
    let width_t = (transform(scale, hi) - transform(scale, lo)) / n as f64;
    let heights = match norm {
        Normalization::Counts => sums,
        Normalization::Fraction | Normalization::Density => {
            let d = match norm {
                Normalization::Density => total * width_t,
                _ => total,
            };
            if d > 0.0 {
                sums.iter().map(|s| s / d).collect()
            } else {
                sums
            }
        }
    };
    Ok(Histogram {
        edges: edges(scale, lo, hi, n),
        heights,
        binned_weight: total,
        skipped: SkippedPoints::new(label, skips),
    })
}

/// Weighted histogram of `values` (weights `None` = 1 each).
///
/// # Errors
/// [`PlotError::EmptySeries`], [`PlotError::LengthMismatch`],
/// [`PlotError::NegativeWeight`], [`PlotError::InvalidBinCount`],
/// [`PlotError::InvalidAxisRange`] (bad fixed range), [`PlotError::NoPlottablePoints`]
/// (no sample could be binned). The error's figure name is `label`.
pub fn histogram(
    label: &str,
    values: &[f64],
    weights: Option<&[f64]>,
    bins: &Bins,
    normalization: Normalization,
) -> Result<Histogram, PlotError> {
    check_bins(label, bins.count)?;
    let w = sample_weights(label, label, values.len(), weights)?;
    let fixed = check_range_parts(label, "bins", bins.scale, bins.range)?;
    let range = match fixed.or_else(|| auto_range(bins.scale, &[(values, w.clone())])) {
        Some(r) => r,
        None => {
            return bin_one(
                label,
                label,
                values,
                &w,
                bins.scale,
                (1.0, 2.0),
                1,
                normalization,
            )
        }
    };
    bin_one(
        label,
        label,
        values,
        &w,
        bins.scale,
        range,
        bins.count,
        normalization,
    )
}

/// Step polylines, colour, line style and label of one histogram series.
type HistOutline = (Vec<Vec<(f64, f64)>>, Rgb, LineStyle, String);

struct PreparedHist {
    title: String,
    x: AxisCoord,
    y: AxisCoord,
    x_label: String,
    y_label: String,
    /// Per series: step segments, colour, line style, label.
    series: Vec<HistOutline>,
    legend: LegendPosition,
}

impl Figure for PreparedHist {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawFail> {
        let body = titled(root, &self.title)?;
        let mut chart = build_chart(
            &body,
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
        let mut entries = vec![];
        for (segs, c, line, label) in &self.series {
            draw_segments(&mut chart, segs, *line, *c)?;
            entries.push(LegendEntry {
                label: label.clone(),
                glyph: LegendGlyph::Line {
                    color: *c,
                    line: *line,
                    marker: None,
                },
            });
        }
        draw_legend(&chart, &entries, self.legend)?;
        Ok(())
    }
}

/// Step outline of a histogram as polylines: bins whose height is drawable on `y` are
/// joined; a non-drawable bin (e.g. 0 on a log axis) breaks the outline.
fn step_segments(h: &Histogram, y: &AxisCoord) -> Vec<Vec<(f64, f64)>> {
    let ok = |v: f64| v.is_finite() && y.contains(v) && (y.scale == Scale::Linear || v > 0.0);
    let base = if y.scale == Scale::Linear && y.contains(0.0) {
        Some(0.0)
    } else {
        None
    };
    let mut segs = vec![];
    let mut cur: Vec<(f64, f64)> = vec![];
    for (i, &v) in h.heights.iter().enumerate() {
        let (e0, e1) = (h.edges[i], h.edges[i + 1]);
        if ok(v) {
            if cur.is_empty() {
                if let Some(b) = base {
                    cur.push((e0, b));
                }
            }
            cur.push((e0, v));
            cur.push((e1, v));
        } else if !cur.is_empty() {
            segs.push(std::mem::take(&mut cur));
        }
    }
    if let (Some(b), Some(&(x, _))) = (base, cur.last()) {
        cur.push((x, b));
    }
    if !cur.is_empty() {
        segs.push(cur);
    }
    segs
}

/// Render a [`HistogramFigure`] to `<path_stem>.svg` and `<path_stem>.png`.
///
/// # Errors
/// [`PlotError::NoSeries`], and per series the errors of [`histogram`]; plus
/// [`PlotError::InvalidSize`] and the write errors naming the file.
pub fn plot_histogram(spec: &HistogramFigure, path_stem: &Path) -> Result<PlotSummary, PlotError> {
    let figure = figure_name(&spec.title, path_stem);
    if spec.series.is_empty() {
        return Err(PlotError::NoSeries { figure });
    }
    check_bins(&figure, spec.bins.count)?;
    let y_range = check_range(&figure, &spec.y_axis)?;
    let fixed = check_range_parts(&figure, &spec.x_label, spec.bins.scale, spec.bins.range)?;
    let mut samples = vec![];
    for s in &spec.series {
        let w = sample_weights(&figure, &s.label, s.values.len(), s.weights.as_deref())?;
        samples.push((s.values.as_slice(), w));
    }
    let range = match fixed.or_else(|| auto_range(spec.bins.scale, &samples)) {
        Some(r) => r,
        None => {
            // Nothing drawable anywhere: report the first series.
            let (vals, w) = &samples[0];
            bin_one(
                &figure,
                &spec.series[0].label,
                vals,
                w,
                spec.bins.scale,
                (1.0, 2.0),
                1,
                spec.normalization,
            )?;
            return Err(PlotError::NoSeries { figure });
        }
    };
    let mut hists = vec![];
    for (s, (vals, w)) in spec.series.iter().zip(&samples) {
        hists.push(bin_one(
            &figure,
            &s.label,
            vals,
            w,
            spec.bins.scale,
            range,
            spec.bins.count,
            spec.normalization,
        )?);
    }
    let x = AxisCoord {
        lo: range.0,
        hi: range.1,
        scale: spec.bins.scale,
    };
    let y = match (y_range, spec.y_axis.scale) {
        (Some(r), s) => AxisCoord {
            lo: r.0,
            hi: r.1,
            scale: s,
        },
        (None, Scale::Linear) => {
            let m = hists
                .iter()
                .flat_map(|h| h.heights.iter().copied())
                .fold(0.0f64, f64::max);
            AxisCoord {
                lo: 0.0,
                hi: if m > 0.0 { 1.08 * m } else { 1.0 },
                scale: Scale::Linear,
            }
        }
        (None, Scale::Log10) => axis_coord(
            Scale::Log10,
            None,
            hists
                .iter()
                .flat_map(|h| h.heights.iter().copied().filter(|v| *v > 0.0)),
        ),
    };
    let series = spec
        .series
        .iter()
        .zip(&hists)
        .enumerate()
        .map(|(i, (s, h))| {
            let line = if s.line == LineStyle::None {
                LineStyle::Solid
            } else {
                s.line
            };
            (
                step_segments(h, &y),
                s.color.unwrap_or(palette_color(i)),
                line,
                s.label.clone(),
            )
        })
        .collect();
    let prepared = PreparedHist {
        title: spec.title.clone(),
        x,
        y,
        x_label: spec.x_label.clone(),
        y_label: spec.y_axis.label.clone(),
        series,
        legend: spec.legend,
    };
    let files = render_both(&prepared, &figure, path_stem, spec.size_px)?;
    Ok(PlotSummary {
        files,
        skipped: hists.into_iter().map(|h| h.skipped).collect(),
    })
}
