//! Axis coordinates (linear / log10) with our own tick placement and labels, and the
//! point filter shared by all figure kinds.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};

use crate::error::PlotError;
use crate::style::{AxisSpec, Scale};

/// Relative margin added on each side of an automatic axis range (fraction of the span,
/// in log10 space for log axes).
const AUTO_MARGIN: f64 = 0.04;

/// One axis as a plotters coordinate: maps `[lo, hi]` (data units) to pixels, linearly or
/// in log10.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AxisCoord {
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    pub(crate) scale: Scale,
}

impl AxisCoord {
    fn t(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => v,
            Scale::Log10 => v.log10(),
        }
    }

    /// Is `v` inside the axis range (inclusive)?
    pub(crate) fn contains(&self, v: f64) -> bool {
        v >= self.lo && v <= self.hi
    }

    /// Tick positions, at most `max_points` of them.
    pub(crate) fn ticks(&self, max_points: usize) -> Vec<f64> {
        if max_points == 0 {
            return vec![];
        }
        let max_points = max_points.max(2);
        match self.scale {
            Scale::Linear => linear_ticks(self.lo, self.hi, max_points),
            Scale::Log10 => log_ticks(self.lo, self.hi, max_points),
        }
    }
}

impl Ranged for AxisCoord {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let (t0, t1) = (self.t(self.lo), self.t(self.hi));
        let f = (self.t(*value) - t0) / (t1 - t0);
        let px = f64::from(limit.0) + f * f64::from(limit.1 - limit.0);
        // Pixel coordinates of drawable points are always in range (points outside the axis
        // were filtered); this only guards the float->int cast.
        px.round().clamp(-1.0e6, 1.0e6) as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        self.ticks(hint.max_num_points())
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for AxisCoord {
    fn format(value: &f64) -> String {
        format_tick(*value)
    }
    fn format_ext(&self, value: &f64) -> String {
        format_tick(*value)
    }
}

/// "Nice" step (1, 2 or 5 × 10^k) giving at most `max_points` ticks over `span`.
fn nice_step(span: f64, max_points: usize) -> f64 {
    let raw = span / (max_points.max(2) - 1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * mag >= raw {
            return m * mag;
        }
    }
    10.0 * mag
}

fn linear_ticks(lo: f64, hi: f64, max_points: usize) -> Vec<f64> {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return vec![];
    }
    let step = nice_step(span, max_points);
    let k0 = (lo / step - 1e-9).ceil() as i64;
    let k1 = (hi / step + 1e-9).floor() as i64;
    (k0..=k1).map(|k| k as f64 * step).collect()
}

fn log_ticks(lo: f64, hi: f64, max_points: usize) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo) {
        return vec![];
    }
    let e0 = (lo.log10() - 1e-9).floor() as i32;
    let e1 = (hi.log10() + 1e-9).ceil() as i32;
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let with_mantissas = |ms: &[f64]| -> Vec<f64> {
        let mut out = vec![];
        for e in e0..=e1 {
            for m in ms {
                let v = m * 10f64.powi(e);
                if inside(v) {
                    out.push(v);
                }
            }
        }
        out
    };
    let decades = with_mantissas(&[1.0]);
    if decades.len() >= 3 {
        if decades.len() <= max_points {
            return decades;
        }
        let every = decades.len().div_ceil(max_points);
        return decades.into_iter().step_by(every).collect();
    }
    let one_two_five = with_mantissas(&[1.0, 2.0, 5.0]);
    if one_two_five.len() >= 3 && one_two_five.len() <= max_points {
        return one_two_five;
    }
    let all = with_mantissas(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    if all.len() >= 3 && all.len() <= max_points {
        return all;
    }
    if one_two_five.len() >= 2 {
        return one_two_five;
    }
    // Less than a factor ~2 of range: linear ticks read best.
    linear_ticks(lo, hi, max_points.min(6))
}

const SUPERSCRIPTS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

fn superscript(e: i32) -> String {
    let mut s = String::new();
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().chars() {
        let d = c.to_digit(10).unwrap_or(0) as usize;
        s.push(SUPERSCRIPTS[d]);
    }
    s
}

/// Tick label: plain decimal for 1e-3 <= |v| < 1e5, otherwise `m×10ᵉ` (`10ᵉ` when m = 1).
pub(crate) fn format_tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            format!("{v}")
        };
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
        if s == "-0" {
            "0".into()
        } else {
            s
        }
    } else {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        let mr = (m * 100.0).round() / 100.0;
        if (mr.abs() - 1.0).abs() < 1e-9 {
            format!("{}10{}", if mr < 0.0 { "−" } else { "" }, superscript(e))
        } else {
            let ms = format!("{mr:.2}");
            let ms = ms.trim_end_matches('0').trim_end_matches('.');
            format!("{ms}×10{}", superscript(e))
        }
    }
}

/// Counts of skipped points of one series.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Skips {
    pub(crate) non_finite: usize,
    pub(crate) non_positive_on_log: usize,
    pub(crate) outside_range: usize,
}

impl Skips {
    pub(crate) fn total(&self) -> usize {
        self.non_finite + self.non_positive_on_log + self.outside_range
    }
}

/// Why a single coordinate is not drawable on an axis (`None` = drawable).
pub(crate) fn classify(v: f64, scale: Scale, range: Option<(f64, f64)>) -> Option<SkipKind> {
    if !v.is_finite() {
        return Some(SkipKind::NonFinite);
    }
    if scale == Scale::Log10 && v <= 0.0 {
        return Some(SkipKind::NonPositive);
    }
    if let Some((a, b)) = range {
        if v < a || v > b {
            return Some(SkipKind::Outside);
        }
    }
    None
}

/// Reason a point was skipped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SkipKind {
    NonFinite,
    NonPositive,
    Outside,
}

impl Skips {
    pub(crate) fn count(&mut self, k: SkipKind) {
        match k {
            SkipKind::NonFinite => self.non_finite += 1,
            SkipKind::NonPositive => self.non_positive_on_log += 1,
            SkipKind::Outside => self.outside_range += 1,
        }
    }
}

/// Check an explicit range for an axis.
pub(crate) fn check_range(figure: &str, axis: &AxisSpec) -> Result<Option<(f64, f64)>, PlotError> {
    check_range_parts(figure, &axis.label, axis.scale, axis.range)
}

/// Check an explicit range given as parts.
pub(crate) fn check_range_parts(
    figure: &str,
    label: &str,
    scale: Scale,
    range: Option<(f64, f64)>,
) -> Result<Option<(f64, f64)>, PlotError> {
    let Some((a, b)) = range else {
        return Ok(None);
    };
    let bad = !a.is_finite() || !b.is_finite() || a >= b || (scale == Scale::Log10 && a <= 0.0);
    if bad {
        return Err(PlotError::InvalidAxisRange {
            figure: figure.to_string(),
            axis: label.to_string(),
            min: a,
            max: b,
            scale: scale.name(),
        });
    }
    Ok(Some((a, b)))
}

/// Axis coordinate for drawable values `vals` (all finite, > 0 for log), or the fixed
/// range if one is given. An automatic range gets [`AUTO_MARGIN`] on each side; a
/// degenerate one (single value) is widened by ±10 % (linear, or ±1 for 0) or a factor
/// 1.5 (log).
pub(crate) fn axis_coord(
    scale: Scale,
    fixed: Option<(f64, f64)>,
    vals: impl Iterator<Item = f64>,
) -> AxisCoord {
    if let Some((lo, hi)) = fixed {
        return AxisCoord { lo, hi, scale };
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        // No data at all: callers report an error before this; a harmless unit axis.
        return match scale {
            Scale::Linear => AxisCoord {
                lo: 0.0,
                hi: 1.0,
                scale,
            },
            Scale::Log10 => AxisCoord {
                lo: 1.0,
                hi: 10.0,
                scale,
            },
        };
    }
    match scale {
        Scale::Linear => {
            if hi == lo {
                let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
                lo -= d;
                hi += d;
            } else {
                let m = AUTO_MARGIN * (hi - lo);
                lo -= m;
                hi += m;
            }
            AxisCoord { lo, hi, scale }
        }
        Scale::Log10 => {
            let (mut a, mut b) = (lo.log10(), hi.log10());
            if b == a {
                a -= 1.5f64.log10();
                b += 1.5f64.log10();
            } else {
                let m = AUTO_MARGIN * (b - a);
                a -= m;
                b += m;
            }
            AxisCoord {
                lo: 10f64.powf(a),
                hi: 10f64.powf(b),
                scale,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_are_decades_for_wide_ranges() {
        assert_eq!(log_ticks(0.5, 2000.0, 10), vec![1.0, 10.0, 100.0, 1000.0]);
    }

    #[test]
    fn log_ticks_narrow_range_still_has_ticks() {
        let t = log_ticks(1.5, 3.0, 10);
        assert!(t.len() >= 2, "{t:?}");
        assert!(t.iter().all(|v| (1.5..=3.0).contains(v)));
    }

    #[test]
    fn linear_ticks_nice() {
        assert_eq!(
            linear_ticks(0.0, 10.0, 6),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
    }

    #[test]
    fn tick_labels() {
        assert_eq!(format_tick(0.1), "0.1");
        assert_eq!(format_tick(1000.0), "1000");
        assert_eq!(format_tick(1e9), "10⁹");
        assert_eq!(format_tick(3e-5), "3×10⁻⁵");
        assert_eq!(format_tick(0.30000000000000004), "0.3");
    }
}
