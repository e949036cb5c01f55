//! Plain-data styling: colours, line styles, markers, axis scales and specs.

/// An sRGB colour, 8 bits per channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Mid grey.
    pub const GREY: Rgb = Rgb(128, 128, 128);
}

/// The qualitative palette used for series without an explicit colour (matplotlib's
/// "tab10" hex values), cycled in series order.
pub const PALETTE: [Rgb; 10] = [
    Rgb(0x1f, 0x77, 0xb4),
    Rgb(0xff, 0x7f, 0x0e),
    Rgb(0x2c, 0xa0, 0x2c),
    Rgb(0xd6, 0x27, 0x28),
    Rgb(0x94, 0x67, 0xbd),
    Rgb(0x8c, 0x56, 0x4b),
    Rgb(0xe3, 0x77, 0xc2),
    Rgb(0x7f, 0x7f, 0x7f),
    Rgb(0xbc, 0xbd, 0x22),
    Rgb(0x17, 0xbe, 0xcf),
];

/// Colour of the `i`-th series when none is given: [`PALETTE`] cycled.
pub fn palette_color(i: usize) -> Rgb {
    PALETTE[i % PALETTE.len()]
}

/// Anchors of matplotlib's "viridis" map at t = 0, 1/8, …, 1 (hex values of the
/// published map), linearly interpolated by [`viridis`].
const VIRIDIS: [Rgb; 9] = [
    Rgb(0x44, 0x01, 0x54),
    Rgb(0x47, 0x2d, 0x7b),
    Rgb(0x3b, 0x52, 0x8b),
    Rgb(0x2c, 0x72, 0x8e),
    Rgb(0x21, 0x91, 0x8c),
    Rgb(0x28, 0xae, 0x80),
    Rgb(0x5e, 0xc9, 0x62),
    Rgb(0xad, 0xdc, 0x30),
    Rgb(0xfd, 0xe7, 0x25),
];

/// Sequential colour map (viridis, piecewise-linear through 9 anchors) at `t` in [0, 1].
/// `t` outside [0, 1] or NaN maps to the nearest end (this is a display colour, not data).
pub fn viridis(t: f64) -> Rgb {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let s = t * (VIRIDIS.len() - 1) as f64;
    let i = (s.floor() as usize).min(VIRIDIS.len() - 2);
    let f = s - i as f64;
    let a = VIRIDIS[i];
    let b = VIRIDIS[i + 1];
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// How a series' points are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Solid line.
    #[default]
    Solid,
    /// Dashed line (8 px dashes, 5 px gaps).
    Dashed,
    /// Dotted line (2 px dashes, 4 px gaps).
    Dotted,
    /// No line: markers only (give a [`Marker`]).
    None,
}

/// Marker shape drawn at every point of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerShape {
    /// Circle.
    Circle,
    /// Square.
    Square,
    /// Upward triangle.
    Triangle,
    /// Diamond.
    Diamond,
    /// Plus sign.
    Plus,
}

/// Marker shapes cycled for groups (so groups differ in shape as well as colour).
pub const MARKER_CYCLE: [MarkerShape; 5] = [
    MarkerShape::Circle,
    MarkerShape::Square,
    MarkerShape::Triangle,
    MarkerShape::Diamond,
    MarkerShape::Plus,
];

/// A marker: shape, size and fill.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker {
    /// Shape.
    pub shape: MarkerShape,
    /// Half-width of the marker in pixels (PNG) / user units (SVG).
    pub size_px: u32,
    /// Filled with the series colour (`true`) or open with a white fill (`false`).
    pub filled: bool,
}

impl Marker {
    /// A filled marker of half-width 4 px.
    pub fn filled(shape: MarkerShape) -> Self {
        Self {
            shape,
            size_px: 4,
            filled: true,
        }
    }
    /// An open (white-filled, coloured outline) marker of half-width 5 px.
    pub fn open(shape: MarkerShape) -> Self {
        Self {
            shape,
            size_px: 5,
            filled: false,
        }
    }
}

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// Linear axis.
    #[default]
    Linear,
    /// Base-10 logarithmic axis (values <= 0 are skipped and counted).
    Log10,
}

impl Scale {
    /// `"linear"` or `"log10"`.
    pub fn name(self) -> &'static str {
        match self {
            Scale::Linear => "linear",
            Scale::Log10 => "log10",
        }
    }
}

/// One axis: label (with units, e.g. `"age [yr]"`), scale and optional fixed range.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxisSpec {
    /// Axis label including units.
    pub label: String,
    /// Linear or log10.
    pub scale: Scale,
    /// Fixed `(min, max)`; `None` = from the data with a small margin. Points outside a
    /// fixed range are skipped and counted (lines are broken there), never clamped.
    pub range: Option<(f64, f64)>,
}

impl AxisSpec {
    /// Linear axis with automatic range.
    pub fn linear(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            scale: Scale::Linear,
            range: None,
        }
    }
    /// Log10 axis with automatic range.
    pub fn log10(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            scale: Scale::Log10,
            range: None,
        }
    }
    /// The same axis with a fixed range.
    pub fn with_range(mut self, min: f64, max: f64) -> Self {
        self.range = Some((min, max));
        self
    }
}

/// Where the legend box goes inside a panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// Upper left corner.
    UpperLeft,
    /// Upper right corner.
    #[default]
    UpperRight,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
    /// No legend.
    Hidden,
}

/// Default figure size in pixels (PNG) / user units (SVG).
pub const DEFAULT_SIZE_PX: (u32, u32) = (900, 650);
