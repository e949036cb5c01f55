//! Typed errors of kelvin-plot.

use std::path::PathBuf;

/// Everything that can go wrong while preparing or writing a figure.
///
/// Every variant names the figure (its title, or the path stem when the title is empty)
/// and, where it applies, the series, the axis or the output path.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The figure has no series (or no panel) at all.
    #[error("figure `{figure}`: no data series given")]
    NoSeries {
        /// Figure title.
        figure: String,
    },
    /// A series was given with zero points.
    #[error("figure `{figure}`: series `{series}` is empty")]
    EmptySeries {
        /// Figure title.
        figure: String,
        /// Series label.
        series: String,
    },
    /// Every point of a series was skipped (non-finite, non-positive on a log axis, or
    /// outside an explicit axis range), so nothing can be drawn.
    #[error(
        "figure `{figure}`: series `{series}` has no plottable point \
         ({non_finite} non-finite, {non_positive_on_log} non-positive on a log axis, \
         {outside_range} outside the axis range)"
    )]
    NoPlottablePoints {
        /// Figure title.
        figure: String,
        /// Series label.
        series: String,
        /// Points with a NaN or infinite coordinate (or weight).
        non_finite: usize,
        /// Points with a coordinate <= 0 on a logarithmic axis.
        non_positive_on_log: usize,
        /// Points outside an explicit axis range or bin range.
        outside_range: usize,
    },
    /// Two arrays that must have the same length do not.
    #[error(
        "figure `{figure}`: series `{series}`: `{what}` has {found} entries, expected {expected}"
    )]
    LengthMismatch {
        /// Figure title.
        figure: String,
        /// Series label.
        series: String,
        /// Which array (e.g. `"y"`, `"weights"`).
        what: &'static str,
        /// Expected length (that of the first array).
        expected: usize,
        /// Actual length.
        found: usize,
    },
    /// A weight is negative (weights must be finite and >= 0; non-finite ones are skipped).
    #[error("figure `{figure}`: series `{series}`: weight[{index}] = {weight} is negative")]
    NegativeWeight {
        /// Figure title.
        figure: String,
        /// Series label.
        series: String,
        /// Index of the offending weight.
        index: usize,
        /// Its value.
        weight: f64,
    },
    /// An explicit axis (or bin) range is unusable: not finite, `min >= max`, or `min <= 0`
    /// on a logarithmic axis.
    #[error("figure `{figure}`: axis `{axis}`: invalid range [{min}, {max}] for a {scale} axis")]
    InvalidAxisRange {
        /// Figure title.
        figure: String,
        /// Axis label.
        axis: String,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
        /// `"linear"` or `"log10"`.
        scale: &'static str,
    },
    /// A bin count is zero or too large.
    #[error("figure `{figure}`: invalid bin count {count} (allowed 1..={max})")]
    InvalidBinCount {
        /// Figure title.
        figure: String,
        /// Requested count.
        count: usize,
        /// Largest allowed count.
        max: usize,
    },
    /// A smoothing width is negative or not finite.
    #[error(
        "figure `{figure}`: invalid smoothing width {sigma_bins} bins (must be finite and >= 0)"
    )]
    InvalidSmoothing {
        /// Figure title.
        figure: String,
        /// Requested Gaussian sigma in bin widths.
        sigma_bins: f64,
    },
    /// The requested image size is outside the supported range.
    #[error(
        "figure `{figure}`: image size {width_px}x{height_px} px outside {min_px}..={max_px} px"
    )]
    InvalidSize {
        /// Figure title.
        figure: String,
        /// Requested width.
        width_px: u32,
        /// Requested height.
        height_px: u32,
        /// Smallest allowed side.
        min_px: u32,
        /// Largest allowed side.
        max_px: u32,
    },
    /// The path stem has no file name (e.g. it is empty, `/` or ends in `..`).
    #[error("path stem `{path}` has no file name")]
    InvalidPathStem {
        /// The stem given.
        path: PathBuf,
    },
    /// The embedded font could not be parsed/registered (should not happen: it is a
    /// checked-in asset).
    #[error("embedded font `{font}` could not be registered with plotters")]
    Font {
        /// Asset file name.
        font: &'static str,
    },
    /// plotters reported a drawing error while rendering `path`.
    #[error("drawing {path}: {detail}")]
    Draw {
        /// Output file being rendered.
        path: PathBuf,
        /// plotters' error message.
        detail: String,
    },
    /// Writing an output file failed.
    #[error("writing {path}: {source}")]
    Io {
        /// Output file.
        path: PathBuf,
        /// Underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Encoding the PNG failed.
    #[error("encoding PNG {path}: {source}")]
    PngEncode {
        /// Output file.
        path: PathBuf,
        /// Underlying encoder error.
        #[source]
        source: png::EncodingError,
    },
}
