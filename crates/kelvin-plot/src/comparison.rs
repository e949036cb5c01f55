//! Paper-vs-model comparison figures: model vs reference with the 1:1 line (top) and the
//! relative residual in per cent with tolerance bands (bottom).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::{axis_coord, check_range, classify, AxisCoord, SkipKind, Skips};
use crate::error::PlotError;
use crate::line::{figure_name, stack};
use crate::render::{
    build_chart, color, draw_legend, draw_markers, draw_segments, render_both, titled, AxesOpts,
    DrawFail, Figure, LegendEntry, LegendGlyph,
};
use crate::style::{
    palette_color, AxisSpec, LegendPosition, LineStyle, Marker, Rgb, Scale, DEFAULT_SIZE_PX,
    MARKER_CYCLE,
};
use crate::summary::{PlotSummary, SkippedPoints};

/// One compared quantity, e.g. the radius of one (mass, f_env, flux, age) grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonPoint {
    /// Group label (points are coloured by group, e.g. `"0.1 F⊕"`).
    pub group: String,
    /// Reference (published) value.
    pub reference: f64,
    /// Model value.
    pub model: f64,
    /// Abscissa of the residual panel (e.g. planet mass).
    pub x: f64,
}

/// A paper-vs-model figure.
///
/// Top panel: model vs reference on equal axes (scale [`Self::value_scale`]) with the
/// 1:1 line. Bottom panel: residual `100 (model − reference) / reference` [%] vs
/// [`ComparisonPoint::x`] with shaded ±[`Self::bands_percent`] bands.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonFigure {
    /// Title (may be empty).
    pub title: String,
    /// Quantity and unit, e.g. `"R_p [R⊕]"`; axis labels are
    /// `"<reference_name> <quantity_label>"` and `"<model_name> <quantity_label>"`.
    pub quantity_label: String,
    /// Name of the reference, e.g. `"CR16 Table 2"`.
    pub reference_name: String,
    /// Name of the model, e.g. `"kelvin"`.
    pub model_name: String,
    /// Scale of both top-panel axes.
    pub value_scale: Scale,
    /// x axis of the residual panel (label with unit, scale, optional range).
    pub residual_x_axis: AxisSpec,
    /// The points (at least one).
    pub points: Vec<ComparisonPoint>,
    /// Half-widths of the shaded residual bands in per cent (e.g. `[2.0, 5.0]`).
    pub bands_percent: Vec<f64>,
    /// Image size.
    pub size_px: (u32, u32),
}

impl ComparisonFigure {
    /// A figure with reference name `"paper"`, model name `"kelvin"`, bands ±2 % and ±5 %,
    /// and size 900×950.
    pub fn new(
        title: impl Into<String>,
        quantity_label: impl Into<String>,
        value_scale: Scale,
        residual_x_axis: AxisSpec,
        points: Vec<ComparisonPoint>,
    ) -> Self {
        Self {
            title: title.into(),
            quantity_label: quantity_label.into(),
            reference_name: "paper".into(),
            model_name: "kelvin".into(),
            value_scale,
            residual_x_axis,
            points,
            bands_percent: vec![2.0, 5.0],
            size_px: (DEFAULT_SIZE_PX.0, 950),
        }
    }
}

struct Group {
    label: String,
    color: Rgb,
    marker: Marker,
    top: Vec<(f64, f64)>,
    bottom: Vec<(f64, f64)>,
}

struct PreparedComparison {
    title: String,
    top_x_label: String,
    top_y_label: String,
    bottom_x_label: String,
    value: AxisCoord,
    res_x: AxisCoord,
    res_y: AxisCoord,
    bands: Vec<f64>,
    groups: Vec<Group>,
}

/// Opacity of each residual band (bands overlap, so inner ones are darker).
const BAND_OPACITY: f64 = 0.13;

impl Figure for PreparedComparison {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawFail> {
        let body = titled(root, &self.title)?;
        let areas = stack(&body, &[0.6, 0.4]);
        let (top_area, bottom_area): (&DrawingArea<DB, Shift>, &DrawingArea<DB, Shift>) =
            match areas.as_slice() {
                [a, b] => (a, b),
                _ => return Err(DrawFail("panel split failed".into())),
            };
        // Top: model vs reference.
        let mut top = build_chart(
            top_area,
            self.value,
            self.value,
            &AxesOpts {
                x_label: Some(&self.top_x_label),
                x_tick_labels: true,
                x_ticks: true,
                y_label: &self.top_y_label,
                y_label_area_px: 90,
            },
        )?;
        let diag = vec![vec![
            (self.value.lo, self.value.lo),
            (self.value.hi, self.value.hi),
        ]];
        draw_segments(&mut top, &diag, LineStyle::Dashed, Rgb::GREY)?;
        for g in &self.groups {
            draw_markers(&mut top, &g.top, g.marker, g.color)?;
        }
        let mut entries: Vec<LegendEntry> = self
            .groups
            .iter()
            .map(|g| LegendEntry {
                label: g.label.clone(),
                glyph: LegendGlyph::Line {
                    color: g.color,
                    line: LineStyle::None,
                    marker: Some(g.marker),
                },
            })
            .collect();
        entries.push(LegendEntry {
            label: "1:1".into(),
            glyph: LegendGlyph::Line {
                color: Rgb::GREY,
                line: LineStyle::Dashed,
                marker: None,
            },
        });
        draw_legend(&top, &entries, LegendPosition::UpperLeft)?;

        // Bottom: residuals with bands.
        let mut bottom = build_chart(
            bottom_area,
            self.res_x,
            self.res_y,
            &AxesOpts {
                x_label: Some(&self.bottom_x_label),
                x_tick_labels: true,
                x_ticks: true,
                y_label: "(model − ref)/ref [%]",
                y_label_area_px: 90,
            },
        )?;
        let band_color = color(Rgb(0x1f, 0x77, 0xb4));
        for b in &self.bands {
            bottom.draw_series(std::iter::once(Rectangle::new(
                [(self.res_x.lo, -b), (self.res_x.hi, *b)],
                band_color.mix(BAND_OPACITY).filled(),
            )))?;
        }
        let zero = vec![vec![(self.res_x.lo, 0.0), (self.res_x.hi, 0.0)]];
        draw_segments(&mut bottom, &zero, LineStyle::Solid, Rgb::GREY)?;
        for g in &self.groups {
            draw_markers(&mut bottom, &g.bottom, g.marker, g.color)?;
        }
        let band_entries: Vec<LegendEntry> = self
            .bands
            .iter()
            .enumerate()
            .map(|(i, b)| LegendEntry {
                label: format!("±{b} %"),
                glyph: LegendGlyph::Patch {
                    color: Rgb(0x1f, 0x77, 0xb4),
                    opacity: 1.0 - (1.0 - BAND_OPACITY).powi(i as i32 + 1),
                },
            })
            .collect();
        draw_legend(&bottom, &band_entries, LegendPosition::UpperRight)?;
        Ok(())
    }
}

/// Render a [`ComparisonFigure`] to `<path_stem>.svg` and `<path_stem>.png`.
///
/// A point is skipped (and counted under its group) if its reference or model value is
/// non-finite or <= 0 on a log value scale, if its residual is not finite (reference 0),
/// or if its x is not drawable on the residual axis. Bands that are not finite and > 0
/// are an [`PlotError::InvalidAxisRange`].
///
/// # Errors
/// [`PlotError::EmptySeries`] (no points), [`PlotError::NoPlottablePoints`] (a group with
/// nothing drawable), [`PlotError::InvalidAxisRange`], [`PlotError::InvalidSize`], and
/// the write errors naming the file.
pub fn plot_comparison(
    spec: &ComparisonFigure,
    path_stem: &Path,
) -> Result<PlotSummary, PlotError> {
    let figure = figure_name(&spec.title, path_stem);
    if spec.points.is_empty() {
        return Err(PlotError::EmptySeries {
            figure,
            series: spec.quantity_label.clone(),
        });
    }
    for &b in &spec.bands_percent {
        if !(b.is_finite() && b > 0.0) {
            return Err(PlotError::InvalidAxisRange {
                figure,
                axis: "residual band [%]".into(),
                min: -b,
                max: b,
                scale: Scale::Linear.name(),
            });
        }
    }
    let x_range = check_range(&figure, &spec.residual_x_axis)?;
    let mut groups: Vec<Group> = vec![];
    let mut skips: Vec<Skips> = vec![];
    for p in &spec.points {
        let gi = match groups.iter().position(|g| g.label == p.group) {
            Some(i) => i,
            None => {
                let i = groups.len();
                let mut marker = Marker::filled(MARKER_CYCLE[i % MARKER_CYCLE.len()]);
                marker.size_px = 5;
                groups.push(Group {
                    label: p.group.clone(),
                    color: palette_color(i),
                    marker,
                    top: vec![],
                    bottom: vec![],
                });
                skips.push(Skips::default());
                i
            }
        };
        let residual = 100.0 * (p.model - p.reference) / p.reference;
        let why = classify(p.reference, spec.value_scale, None)
            .or(classify(p.model, spec.value_scale, None))
            .or((!residual.is_finite()).then_some(SkipKind::NonFinite))
            .or(classify(p.x, spec.residual_x_axis.scale, x_range));
        match why {
            Some(k) => skips[gi].count(k),
            None => {
                groups[gi].top.push((p.reference, p.model));
                groups[gi].bottom.push((p.x, residual));
            }
        }
    }
    for (g, s) in groups.iter().zip(&skips) {
        if g.top.is_empty() {
            return Err(PlotError::NoPlottablePoints {
                figure,
                series: g.label.clone(),
                non_finite: s.non_finite,
                non_positive_on_log: s.non_positive_on_log,
                outside_range: s.outside_range,
            });
        }
    }
    let value = axis_coord(
        spec.value_scale,
        None,
        groups
            .iter()
            .flat_map(|g| g.top.iter().flat_map(|&(a, b)| [a, b])),
    );
    let res_x = axis_coord(
        spec.residual_x_axis.scale,
        x_range,
        groups.iter().flat_map(|g| g.bottom.iter().map(|p| p.0)),
    );
    let max_res = groups
        .iter()
        .flat_map(|g| g.bottom.iter().map(|p| p.1.abs()))
        .chain(spec.bands_percent.iter().copied())
        .fold(0.0f64, f64::max);
    let half = if max_res > 0.0 { 1.15 * max_res } else { 1.0 };
    let res_y = AxisCoord {
        lo: -half,
        hi: half,
        scale: Scale::Linear,
    };
    let mut bands = spec.bands_percent.clone();
    bands.sort_by(|a, b| b.total_cmp(a));
    let skipped = groups
        .iter()
        .zip(&skips)
        .map(|(g, s)| SkippedPoints::new(&g.label, *s))
        .collect();
    let prepared = PreparedComparison {
        title: spec.title.clone(),
        top_x_label: format!("{} {}", spec.reference_name, spec.quantity_label),
        top_y_label: format!("{} {}", spec.model_name, spec.quantity_label),
        bottom_x_label: spec.residual_x_axis.label.clone(),
        value,
        res_x,
        res_y,
        bands,
        groups,
    };
    let files = render_both(&prepared, &figure, path_stem, spec.size_px)?;
    Ok(PlotSummary { files, skipped })
}
