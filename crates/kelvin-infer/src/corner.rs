//! The corner plot of the posterior samples: 1-D histograms on the diagonal, 2-D histograms
//! (grey scale, with the 68 % and 95 % interval lines of each axis) below it. SVG and PNG.

use crate::InferError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The font embedded for PNG text: kelvin-plot's (DejaVu Sans), so the corner plot matches
/// every other kelvin figure.
const DEJAVU_SANS: &[u8] = kelvin_plot::EMBEDDED_FONT;
const FAMILY: &str = kelvin_plot::FONT_FAMILY;

/// One axis of the corner plot.
#[derive(Debug, Clone)]
pub struct CornerAxis {
    /// Label (with the unit).
    pub label: String,
    /// Values (already transformed, e.g. log10).
    pub values: Vec<f64>,
    /// A reference value to mark (e.g. the truth of an injection), if any.
    pub marker: Option<f64>,
}

const BINS: usize = 30;

fn range(v: &[f64]) -> Option<(f64, f64)> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.len() < 2 {
        return None;
    }
    s.sort_by(f64::total_cmp);
    let q = |p: f64| s[((s.len() - 1) as f64 * p) as usize];
    let (lo, hi) = (q(0.002), q(0.998));
    let pad = ((hi - lo) * 0.05).max(1e-6 * lo.abs().max(1e-12));
    Some((lo - pad, hi + pad))
}

fn pct(v: &[f64], p: f64) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return f64::NAN;
    }
    s.sort_by(f64::total_cmp);
    s[((s.len() - 1) as f64 * p) as usize]
}

/// Draws the corner plot on `root`; the error is the backend's (its text becomes the
/// [`InferError::Plot`] detail).
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    axes: &[CornerAxis],
    title: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.titled(title, (FAMILY, 18))?;
    let n = axes.len();
    let ranges: Vec<(f64, f64)> = axes
        .iter()
        .map(|a| range(&a.values).unwrap_or((0.0, 1.0)))
        .collect();
    let panels = root.split_evenly((n, n));
    for (idx, area) in panels.iter().enumerate() {
        let (row, col) = (idx / n, idx % n);
        if col > row {
            continue;
        }
        let (xlo, xhi) = ranges[col];
        let xlab = if row == n - 1 {
            axes[col].label.as_str()
        } else {
            ""
        };
        let ylab = if col == 0 && row > 0 {
            axes[row].label.as_str()
        } else {
            ""
        };
        let mut b = ChartBuilder::on(area);
        b.margin(4)
            .x_label_area_size(if row == n - 1 { 38 } else { 14 })
            .y_label_area_size(if col == 0 { 48 } else { 14 });
        if row == col {
            let xs = &axes[col].values;
            let mut h = vec![0.0f64; BINS];
            for &x in xs.iter().filter(|x| x.is_finite()) {
                let k = ((x - xlo) / (xhi - xlo) * BINS as f64).floor();
                if k >= 0.0 && (k as usize) < BINS {
                    h[k as usize] += 1.0;
                }
            }
            let hmax = h.iter().copied().fold(1.0, f64::max);
            let mut c = b.build_cartesian_2d(xlo..xhi, 0.0..hmax * 1.1)?;
            c.configure_mesh()
                .disable_mesh()
                .x_desc(xlab)
                .y_labels(0)
                .x_labels(4)
                .label_style((FAMILY, 11))
                .draw()?;
            let w = (xhi - xlo) / BINS as f64;
            c.draw_series(h.iter().enumerate().map(|(k, &v)| {
                let x0 = xlo + k as f64 * w;
                Rectangle::new([(x0, 0.0), (x0 + w, v)], RGBColor(70, 110, 170).filled())
            }))?;
            for p in [0.158_655, 0.5, 0.841_345] {
                let q = pct(xs, p);
                c.draw_series(std::iter::once(PathElement::new(
                    vec![(q, 0.0), (q, hmax * 1.1)],
                    BLACK.stroke_width(if p == 0.5 { 2 } else { 1 }),
                )))?;
            }
            if let Some(m) = axes[col].marker {
                c.draw_series(std::iter::once(PathElement::new(
                    vec![(m, 0.0), (m, hmax * 1.1)],
                    RED.stroke_width(2),
                )))?;
            }
        } else {
            let (ylo, yhi) = ranges[row];
            let mut c = b.build_cartesian_2d(xlo..xhi, ylo..yhi)?;
            c.configure_mesh()
                .disable_mesh()
                .x_desc(xlab)
                .y_desc(ylab)
                .x_labels(if row == n - 1 { 4 } else { 0 })
                .y_labels(if col == 0 { 4 } else { 0 })
                .label_style((FAMILY, 11))
                .draw()?;
            let mut h = vec![0.0f64; BINS * BINS];
            for (&x, &y) in axes[col].values.iter().zip(&axes[row].values) {
                let i = ((x - xlo) / (xhi - xlo) * BINS as f64).floor();
                let j = ((y - ylo) / (yhi - ylo) * BINS as f64).floor();
                if i >= 0.0 && j >= 0.0 && (i as usize) < BINS && (j as usize) < BINS {
                    h[i as usize * BINS + j as usize] += 1.0;
                }
            }
            let hmax = h.iter().copied().fold(1.0, f64::max);
            let (wx, wy) = ((xhi - xlo) / BINS as f64, (yhi - ylo) / BINS as f64);
            c.draw_series(
                h.iter()
                    .enumerate()
                    .filter(|(_, &v)| v > 0.0)
                    .map(|(k, &v)| {
                        let (i, j) = (k / BINS, k % BINS);
                        let g = (235.0 * (1.0 - (v / hmax).sqrt())) as u8;
                        let (x0, y0) = (xlo + i as f64 * wx, ylo + j as f64 * wy);
                        Rectangle::new([(x0, y0), (x0 + wx, y0 + wy)], RGBColor(g, g, g).filled())
                    }),
            )?;
            if let (Some(mx), Some(my)) = (axes[col].marker, axes[row].marker) {
                c.draw_series(std::iter::once(Circle::new((mx, my), 4, RED.filled())))?;
            }
        }
    }
    Ok(())
}

/// Writes `<stem>.svg` and `<stem>.png`.
pub fn write_corner(stem: &Path, axes: &[CornerAxis], title: &str) -> Result<(), InferError> {
    let n = axes.len().max(1) as u32;
    let size = (230 * n + 60, 230 * n + 60);
    let svg_path = stem.with_extension("svg");
    let png_path = stem.with_extension("png");
    let fail = |path: &Path, detail: String| InferError::Plot {
        path: path.to_path_buf(),
        detail,
    };
    // Text needs a registered font (ab_glyph), for SVG layout as for PNG; once per process.
    static FONT: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *FONT.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if !ok {
        return Err(fail(
            &png_path,
            "the embedded font could not be registered".into(),
        ));
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(&root, axes, title).map_err(|d| fail(&svg_path, d.to_string()))?;
        root.present().map_err(|d| fail(&svg_path, d.to_string()))?;
    }
    kelvin::io::write_atomic(&svg_path, &svg)?;
    let mut rgb = vec![255u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        draw(&root, axes, title).map_err(|d| fail(&png_path, d.to_string()))?;
        root.present().map_err(|d| fail(&png_path, d.to_string()))?;
    }
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, size.0, size.1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc
            .write_header()
            .map_err(|d| fail(&png_path, d.to_string()))?;
        w.write_image_data(&rgb)
            .map_err(|d| fail(&png_path, d.to_string()))?;
    }
    kelvin::io::write_atomic_bytes(&png_path, &bytes)?;
    Ok(())
}
