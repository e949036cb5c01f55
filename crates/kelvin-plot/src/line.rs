//! Line figures: named (x, y) series on one or more panels sharing the x axis, and
//! families of curves (e.g. radius vs mass for several envelope fractions).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::{axis_coord, check_range, classify, AxisCoord, Skips};
use crate::error::PlotError;
use crate::render::{
    build_chart, draw_legend, draw_markers, draw_segments, render_both, titled, AxesOpts, DrawFail,
    Figure, LegendEntry, LegendGlyph,
};
use crate::style::{
    palette_color, viridis, AxisSpec, LegendPosition, LineStyle, Marker, MarkerShape, Rgb,
    DEFAULT_SIZE_PX,
};
use crate::summary::{PlotSummary, SkippedPoints};

/// One named (x, y) series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text (an empty label keeps the series out of the legend).
    pub label: String,
    /// x values (same length as `y`).
    pub x: Vec<f64>,
    /// y values.
    pub y: Vec<f64>,
    /// How points are joined ([`LineStyle::None`] for reference points).
    pub line: LineStyle,
    /// Marker drawn at each point, if any.
    pub marker: Option<Marker>,
    /// Colour; `None` = [`crate::PALETTE`] by series position in its panel.
    pub color: Option<Rgb>,
}

impl Series {
    /// A solid line without markers.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            line: LineStyle::Solid,
            marker: None,
            color: None,
        }
    }

    /// Unjoined reference points (e.g. values from the paper) with open markers.
    pub fn points(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, shape: MarkerShape) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            line: LineStyle::None,
            marker: Some(Marker::open(shape)),
            color: None,
        }
    }

    /// The same series with another line style.
    pub fn with_line(mut self, line: LineStyle) -> Self {
        self.line = line;
        self
    }

    /// The same series with markers.
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }

    /// The same series with a fixed colour.
    pub fn with_color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }
}

/// One panel: a y axis and its series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// The y axis.
    pub y_axis: AxisSpec,
    /// Series drawn in this panel (at least one).
    pub series: Vec<Series>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Relative height of this panel in a stack (> 0; panels share the height in
    /// proportion).
    pub height_weight: f64,
}

impl Panel {
    /// A panel with the legend upper right and weight 1.
    pub fn new(y_axis: AxisSpec, series: Vec<Series>) -> Self {
        Self {
            y_axis,
            series,
            legend: LegendPosition::UpperRight,
            height_weight: 1.0,
        }
    }

    /// The same panel with another legend position.
    pub fn with_legend(mut self, legend: LegendPosition) -> Self {
        self.legend = legend;
        self
    }

    /// The same panel with another relative height.
    pub fn with_height_weight(mut self, w: f64) -> Self {
        self.height_weight = w;
        self
    }
}

/// A line figure: one or more panels stacked vertically, sharing the x axis (only the
/// bottom panel shows x tick labels and the x label).
#[derive(Debug, Clone, PartialEq)]
pub struct LineFigure {
    /// Title drawn on top (may be empty).
    pub title: String,
    /// The shared x axis.
    pub x_axis: AxisSpec,
    /// Panels, top to bottom (at least one).
    pub panels: Vec<Panel>,
    /// Image size in px (PNG) / user units (SVG).
    pub size_px: (u32, u32),
}

impl LineFigure {
    /// A one-panel figure of [`DEFAULT_SIZE_PX`].
    pub fn new(title: impl Into<String>, x_axis: AxisSpec, panel: Panel) -> Self {
        Self {
            title: title.into(),
            x_axis,
            panels: vec![panel],
            size_px: DEFAULT_SIZE_PX,
        }
    }

    /// The same figure with one more panel below (sharing x).
    pub fn with_panel(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self
    }

    /// The same figure with another size.
    pub fn with_size(mut self, size_px: (u32, u32)) -> Self {
        self.size_px = size_px;
        self
    }
}

/// Alias kept for the name used in the design notes.
pub type LinePlot = LineFigure;

/// A family of curves (one per parameter value) plus optional reference points, on one
/// panel. Curves without a colour get a sequential (viridis) colour by position, so the
/// family reads as an ordered parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveFamily {
    /// Title (may be empty).
    pub title: String,
    /// x axis (typically [`crate::Scale::Log10`] mass).
    pub x_axis: AxisSpec,
    /// y axis.
    pub y_axis: AxisSpec,
    /// The curves, in parameter order; their labels carry the parameter value
    /// (e.g. `"f_env = 1 %"`).
    pub curves: Vec<Series>,
    /// Reference series drawn on top (e.g. the paper's points), palette-coloured.
    pub reference: Vec<Series>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Image size.
    pub size_px: (u32, u32),
}

/// A validated series ready to draw.
#[derive(Debug, Clone)]
pub(crate) struct PreparedSeries {
    pub(crate) label: String,
    pub(crate) segments: Vec<Vec<(f64, f64)>>,
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) line: LineStyle,
    pub(crate) marker: Option<Marker>,
    pub(crate) color: Rgb,
}

impl PreparedSeries {
    pub(crate) fn legend_entry(&self) -> Option<LegendEntry> {
        (!self.label.is_empty()).then(|| LegendEntry {
            label: self.label.clone(),
            glyph: LegendGlyph::Line {
                color: self.color,
                line: self.line,
                marker: self.marker,
            },
        })
    }
}

/// Filter a series against two axes: checks lengths, drops non-drawable points (breaking
/// lines there), and errors if nothing is left.
pub(crate) fn prepare_series(
    figure: &str,
    s: &Series,
    x_axis: &AxisSpec,
    x_range: Option<(f64, f64)>,
    y_axis: &AxisSpec,
    y_range: Option<(f64, f64)>,
    default_color: Rgb,
) -> Result<(PreparedSeries, Skips), PlotError> {
    if s.x.is_empty() && s.y.is_empty() {
        return Err(PlotError::EmptySeries {
            figure: figure.to_string(),
            series: s.label.clone(),
        });
    }
    if s.x.len() != s.y.len() {
        return Err(PlotError::LengthMismatch {
            figure: figure.to_string(),
            series: s.label.clone(),
            what: "y",
            expected: s.x.len(),
            found: s.y.len(),
        });
    }
    let mut skips = Skips::default();
    let mut segments = vec![];
    let mut current: Vec<(f64, f64)> = vec![];
    let mut points = vec![];
    for (&x, &y) in s.x.iter().zip(&s.y) {
        let why = classify(x, x_axis.scale, x_range).or(classify(y, y_axis.scale, y_range));
        match why {
            Some(k) => {
                skips.count(k);
                if !current.is_empty() {
                    segments.push(std::mem::take(&mut current));
                }
            }
            None => {
                current.push((x, y));
                points.push((x, y));
            }
        }
    }
    if !current.is_empty() {
        segments.push(current);
    }
    if points.is_empty() {
        return Err(PlotError::NoPlottablePoints {
            figure: figure.to_string(),
            series: s.label.clone(),
            non_finite: skips.non_finite,
            non_positive_on_log: skips.non_positive_on_log,
            outside_range: skips.outside_range,
        });
    }
    Ok((
        PreparedSeries {
            label: s.label.clone(),
            segments,
            points,
            line: s.line,
            marker: s.marker,
            color: s.color.unwrap_or(default_color),
        },
        skips,
    ))
}

/// Draw prepared series (lines first, then markers, so markers sit on top).
pub(crate) fn draw_prepared<DB: DrawingBackend>(
    chart: &mut crate::render::Chart<'_, DB>,
    series: &[PreparedSeries],
) -> Result<(), DrawFail> {
    for s in series {
        draw_segments(chart, &s.segments, s.line, s.color)?;
    }
    for s in series {
        if let Some(m) = s.marker {
            draw_markers(chart, &s.points, m, s.color)?;
        }
    }
    Ok(())
}

struct PreparedPanel {
    y: AxisCoord,
    y_label: String,
    series: Vec<PreparedSeries>,
    legend: LegendPosition,
    weight: f64,
}

struct PreparedLines {
    title: String,
    x: AxisCoord,
    x_label: String,
    panels: Vec<PreparedPanel>,
}

/// Width reserved left of each panel for y tick labels and the y description.
const Y_LABEL_AREA_PX: u32 = 90;

/// Split `area` vertically in proportion to `weights`.
pub(crate) fn stack<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    weights: &[f64],
) -> Vec<DrawingArea<DB, Shift>> {
    let total: f64 = weights.iter().sum();
    let (_, h) = area.dim_in_pixel();
    let mut out = vec![];
    let mut rest = area.clone();
    let mut used = 0.0;
    for (i, w) in weights.iter().enumerate() {
        if i + 1 == weights.len() {
            out.push(rest.clone());
            break;
        }
        used += w;
        let (_, rh) = rest.dim_in_pixel();
        let taken = f64::from(h) - f64::from(rh);
        let cut = (f64::from(h) * used / total - taken).round().max(1.0) as i32;
        let (top, bottom) = rest.split_vertically(cut);
        out.push(top);
        rest = bottom;
    }
    out
}

impl Figure for PreparedLines {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawFail> {
        let body = titled(root, &self.title)?;
        let weights: Vec<f64> = self.panels.iter().map(|p| p.weight).collect();
        let areas = stack(&body, &weights);
        let n = self.panels.len();
        for (i, (p, area)) in self.panels.iter().zip(&areas).enumerate() {
            let opts = AxesOpts {
                x_label: (i + 1 == n).then_some(self.x_label.as_str()),
                x_tick_labels: i + 1 == n,
                x_ticks: true,
                y_label: &p.y_label,
                y_label_area_px: Y_LABEL_AREA_PX,
            };
            let mut chart = build_chart(area, self.x, p.y, &opts)?;
            draw_prepared(&mut chart, &p.series)?;
            let entries: Vec<LegendEntry> = p
                .series
                .iter()
                .filter_map(PreparedSeries::legend_entry)
                .collect();
            draw_legend(&chart, &entries, p.legend)?;
        }
        Ok(())
    }
}

pub(crate) fn figure_name(title: &str, stem: &Path) -> String {
    if title.is_empty() {
        stem.display().to_string()
    } else {
        title.to_string()
    }
}

/// Render a [`LineFigure`] to `<path_stem>.svg` and `<path_stem>.png`.
///
/// Non-finite points, points <= 0 on a log axis and points outside a fixed axis range are
/// skipped (lines are broken there) and counted in the returned summary.
///
/// # Errors
/// [`PlotError::NoSeries`] (no panel or a panel without series),
/// [`PlotError::EmptySeries`], [`PlotError::LengthMismatch`],
/// [`PlotError::NoPlottablePoints`], [`PlotError::InvalidAxisRange`],
/// [`PlotError::InvalidSize`], and the write errors [`PlotError::Io`] /
/// [`PlotError::Draw`] / [`PlotError::PngEncode`] naming the file.
pub fn plot_lines(spec: &LineFigure, path_stem: &Path) -> Result<PlotSummary, PlotError> {
    let figure = figure_name(&spec.title, path_stem);
    if spec.panels.is_empty() || spec.panels.iter().any(|p| p.series.is_empty()) {
        return Err(PlotError::NoSeries { figure });
    }
    let x_range = check_range(&figure, &spec.x_axis)?;
    let mut skipped = vec![];
    let mut staged = vec![];
    for p in &spec.panels {
        let y_range = check_range(&figure, &p.y_axis)?;
        let mut series = vec![];
        for (i, s) in p.series.iter().enumerate() {
            let (ps, sk) = prepare_series(
                &figure,
                s,
                &spec.x_axis,
                x_range,
                &p.y_axis,
                y_range,
                palette_color(i),
            )?;
            skipped.push(SkippedPoints::new(&s.label, sk));
            series.push(ps);
        }
        staged.push((p, y_range, series));
    }
    let x = axis_coord(
        spec.x_axis.scale,
        x_range,
        staged
            .iter()
            .flat_map(|(_, _, ss)| ss.iter().flat_map(|s| s.points.iter().map(|p| p.0))),
    );
    let panels = staged
        .into_iter()
        .map(|(p, y_range, series)| PreparedPanel {
            y: axis_coord(
                p.y_axis.scale,
                y_range,
                series.iter().flat_map(|s| s.points.iter().map(|q| q.1)),
            ),
            y_label: p.y_axis.label.clone(),
            series,
            legend: p.legend,
            weight: if p.height_weight.is_finite() && p.height_weight > 0.0 {
                p.height_weight
            } else {
                1.0
            },
        })
        .collect();
    let prepared = PreparedLines {
        title: spec.title.clone(),
        x,
        x_label: spec.x_axis.label.clone(),
        panels,
    };
    let files = render_both(&prepared, &figure, path_stem, spec.size_px)?;
    Ok(PlotSummary { files, skipped })
}

/// Render a [`CurveFamily`] (one panel; curves viridis-coloured in order, then the
/// reference series palette-coloured on top). Same skipping and errors as [`plot_lines`].
///
/// # Errors
/// As [`plot_lines`].
pub fn plot_grid_lines(spec: &CurveFamily, path_stem: &Path) -> Result<PlotSummary, PlotError> {
    let n = spec.curves.len();
    let mut series: Vec<Series> = spec
        .curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let t = if n > 1 {
                i as f64 / (n - 1) as f64 * 0.9
            } else {
                0.0
            };
            let mut c = c.clone();
            c.color = c.color.or(Some(viridis(t)));
            c
        })
        .collect();
    series.extend(spec.reference.iter().enumerate().map(|(i, r)| {
        let mut r = r.clone();
        r.color = r.color.or(Some(palette_color(i + 3)));
        r
    }));
    let fig = LineFigure {
        title: spec.title.clone(),
        x_axis: spec.x_axis.clone(),
        panels: vec![Panel {
            y_axis: spec.y_axis.clone(),
            series,
            legend: spec.legend,
            height_weight: 1.0,
        }],
        size_px: spec.size_px,
    };
    plot_lines(&fig, path_stem)
}
