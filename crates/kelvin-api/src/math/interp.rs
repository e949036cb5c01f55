//! Piecewise-cubic Hermite interpolation in one and two dimensions, with derivatives.
//!
//! Node slopes come from the three-point (parabolic) finite-difference formula on a
//! non-uniform grid, one-sided at edges and next to missing values. The interpolant is C¹:
//! value and first derivatives are continuous across cells, which is what a Newton solver
//! differentiating through a table needs. In 2-D it is the tensor-product (bicubic) Hermite
//! form with cross-derivatives from the same formula. Missing table entries are NaN; a cell
//! touching one is reported as outside the table.

use thiserror::Error;

/// Errors building an interpolant.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum InterpError {
    /// An axis has fewer than two points, is not strictly increasing or is not finite.
    #[error(
        "axis is not a strictly increasing list of at least two finite points (at index {index})"
    )]
    BadAxis {
        /// First offending index.
        index: usize,
    },
    /// The value array does not match the axes.
    #[error("expected {expected} values, got {got}")]
    Shape {
        /// nx · ny.
        expected: usize,
        /// Length given.
        got: usize,
    },
}

/// A strictly increasing grid axis with O(1) lookup: direct when uniform, through a table of
/// starting cells otherwise.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pts: Vec<f64>,
    /// (first point, 1/spacing) when the spacing is uniform to 1e-9 relative.
    uniform: Option<(f64, f64)>,
    /// A non-uniform axis: 1/width of [`HINT_BINS_PER_CELL`]·(n − 1) equal bins over the
    /// axis, and per bin a cell at or below the one holding the bin's points, from which
    /// [`Axis::locate`] walks up (usually no step; at most the cells that share one bin).
    hint: Option<(f64, Vec<u32>)>,
}

/// Bins per cell of the starting-cell table of a non-uniform [`Axis`].
const HINT_BINS_PER_CELL: usize = 4;

impl Axis {
    /// Builds an axis from strictly increasing finite points.
    pub fn new(pts: Vec<f64>) -> Result<Self, InterpError> {
        if pts.len() < 2 {
            return Err(InterpError::BadAxis { index: pts.len() });
        }
        for (i, w) in pts.windows(2).enumerate() {
            if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
                return Err(InterpError::BadAxis { index: i + 1 });
            }
        }
        let h = pts[1] - pts[0];
        let uniform = pts
            .windows(2)
            .all(|w| ((w[1] - w[0]) - h).abs() <= 1e-9 * h.abs().max(1.0))
            .then(|| (pts[0], 1.0 / h));
        let hint = uniform.is_none().then(|| {
            let n = pts.len();
            let bins = HINT_BINS_PER_CELL * (n - 1);
            let inv_w = bins as f64 / (pts[n - 1] - pts[0]);
            // Bin b holds x with ⌊(x − x₀)·inv_w⌋ = b, i.e. x ≥ x₀ + b/inv_w up to rounding:
            // its entry is the cell of the bin's lower edge, one lower for the rounding.
            let mut cell = 0usize;
            let table = (0..=bins)
                .map(|b| {
                    let lo = pts[0] + b as f64 / inv_w;
                    while cell + 2 < n && pts[cell + 1] <= lo {
                        cell += 1;
                    }
                    u32::try_from(cell.saturating_sub(1)).unwrap_or(u32::MAX)
                })
                .collect();
            (inv_w, table)
        });
        Ok(Self { pts, uniform, hint })
    }

    /// The points.
    pub fn points(&self) -> &[f64] {
        &self.pts
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.pts.len()
    }

    /// Always false: an axis has at least two points.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// First point.
    pub fn min(&self) -> f64 {
        self.pts[0]
    }

    /// Last point.
    pub fn max(&self) -> f64 {
        self.pts[self.pts.len() - 1]
    }

    /// The cell `i` with `pts[i] ≤ x ≤ pts[i+1]` and the fractional position in it, or `None`
    /// outside the axis (or for NaN).
    #[inline]
    pub fn locate(&self, x: f64) -> Option<(usize, f64)> {
        let n = self.pts.len();
        if !(x >= self.pts[0] && x <= self.pts[n - 1]) {
            return None;
        }
        // x ≥ pts[0] here: the cell indices below are converted through u32, cheaper than the
        // saturating f64 → usize (an axis has far fewer than 2³² points).
        let i = match (&self.uniform, &self.hint) {
            (Some((x0, inv_h)), _) => (((x - x0) * inv_h) as u32 as usize).min(n - 2),
            (None, Some((inv_w, table))) => {
                // The last i ≤ n − 2 with pts[i] ≤ x (as a binary search finds it).
                let b = ((x - self.pts[0]) * inv_w) as u32 as usize;
                let mut i = table.get(b).map_or(0, |&c| c as usize);
                while i > 0 && self.pts[i] > x {
                    i -= 1;
                }
                while i + 2 < n && self.pts[i + 1] <= x {
                    i += 1;
                }
                i
            }
            (None, None) => self.pts.partition_point(|&p| p <= x).clamp(1, n - 1) - 1,
        };
        let h = self.pts[i + 1] - self.pts[i];
        Some((i, (x - self.pts[i]) / h))
    }

    /// Width of cell `i`.
    #[inline]
    fn width(&self, i: usize) -> f64 {
        self.pts[i + 1] - self.pts[i]
    }
}

/// Node slopes of samples `f` on `x`: three-point formula inside, one-sided at edges and next
/// to NaN neighbours; NaN where `f` itself is NaN or isolated (all NaN if `f` and `x` differ
/// in length). Shared by every table interpolant of kelvin, so they all use the same slopes.
pub fn node_slopes(x: &[f64], f: &[f64]) -> Vec<f64> {
    let mut out = vec![f64::NAN; x.len()];
    if f.len() == x.len() {
        node_slopes_strided(x, f, 1, &mut out);
    }
    out
}

/// [`node_slopes`] of the samples `f[k · stride]` (k < `x.len()`), written to
/// `out[k · stride]`: a row or column of a table stored `[i * ny + j]`, in place.
fn node_slopes_strided(x: &[f64], f: &[f64], stride: usize, out: &mut [f64]) {
    let n = x.len();
    if n == 0 {
        return;
    }
    // A window (f[i−1], f[i], f[i+1]) slides along: each sample is read once; a missing
    // neighbour (beyond an end, or NaN) is NaN.
    let (mut f_left, mut f_here) = (f64::NAN, f[0]);
    for i in 0..n {
        let f_right = if i + 1 < n {
            f[(i + 1) * stride]
        } else {
            f64::NAN
        };
        out[i * stride] = if f_here.is_nan() {
            f64::NAN
        } else {
            match (!f_left.is_nan(), !f_right.is_nan()) {
                (true, true) => {
                    let h0 = x[i] - x[i - 1];
                    let h1 = x[i + 1] - x[i];
                    (h0 * h0 * f_right - h1 * h1 * f_left + (h1 * h1 - h0 * h0) * f_here)
                        / (h0 * h1 * (h0 + h1))
                }
                (true, false) => (f_here - f_left) / (x[i] - x[i - 1]),
                (false, true) => (f_right - f_here) / (x[i + 1] - x[i]),
                (false, false) => f64::NAN,
            }
        };
        f_left = f_here;
        f_here = f_right;
    }
}

/// Cubic Hermite basis at `t` ∈ [0, 1] for a cell of width `h`: returns the value and the
/// x-derivative of `f0, m0, f1, m1` combined.
#[inline]
fn hermite(t: f64, h: f64, f0: f64, m0: f64, f1: f64, m1: f64) -> (f64, f64) {
    let t2 = t * t;
    let t3 = t2 * t;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    let d00 = 6.0 * t2 - 6.0 * t;
    let d10 = 3.0 * t2 - 4.0 * t + 1.0;
    let d11 = 3.0 * t2 - 2.0 * t;
    let v = h00 * f0 + h10 * h * m0 + h01 * f1 + h11 * h * m1;
    let d = (d00 * (f0 - f1)) / h + d10 * m0 + d11 * m1;
    (v, d)
}

/// Power-form coefficients `[c0, c1, c2, c3]` in t ∈ [0, 1] of the cubic Hermite
/// interpolant with end values `f0`, `f1` and end slopes (per unit t) `p0`, `p1`:
/// c = [f0, p0, 3Δ − 2p0 − p1, −2Δ + p0 + p1] with Δ = f1 − f0 (formed first, so nearby end
/// values lose nothing to cancellation).
#[inline]
fn hermite_power(f0: f64, f1: f64, p0: f64, p1: f64) -> [f64; 4] {
    let d = f1 - f0;
    [f0, p0, 3.0 * d - 2.0 * p0 - p1, -2.0 * d + p0 + p1]
}

/// Power-form coefficients `a[m·4 + n]` of the bicubic Hermite interpolant on the unit cell,
/// f(t_x, t_y) = Σ a_mn t_x^m t_y^n, from the node data `[f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y]` at the
/// corners (0,0), (0,1), (1,0), (1,1) of a cell of widths `hx`, `hy` (tensor product of the
/// cubic Hermite form: first along y for f and ∂f/∂x at each x-end, then along x for each
/// power of t_y). A non-finite corner datum makes coefficients non-finite.
pub fn bicubic_power_coefficients(corner: &[[f64; 4]; 4], hx: f64, hy: f64) -> [f64; 16] {
    // Along y at x-end a: coefficients of f and of ∂f/∂x (the latter scaled by hx).
    let along_y = |a: usize| {
        let (lo, hi) = (&corner[2 * a], &corner[2 * a + 1]);
        let f = hermite_power(lo[0], hi[0], hy * lo[2], hy * hi[2]);
        let fx = hermite_power(hx * lo[1], hx * hi[1], hx * hy * lo[3], hx * hy * hi[3]);
        (f, fx)
    };
    let (f0, fx0) = along_y(0);
    let (f1, fx1) = along_y(1);
    let mut a = [0.0; 16];
    for n in 0..4 {
        let c = hermite_power(f0[n], f1[n], fx0[n], fx1[n]);
        for m in 0..4 {
            a[m * 4 + n] = c[m];
        }
    }
    a
}

/// A 1-D C¹ piecewise-cubic Hermite interpolant.
#[derive(Debug, Clone, PartialEq)]
pub struct Hermite1 {
    axis: Axis,
    f: Vec<f64>,
    m: Vec<f64>,
}

impl Hermite1 {
    /// Builds the interpolant of `f` sampled on `x` (NaN marks a missing sample).
    pub fn new(x: Vec<f64>, f: Vec<f64>) -> Result<Self, InterpError> {
        if f.len() != x.len() {
            return Err(InterpError::Shape {
                expected: x.len(),
                got: f.len(),
            });
        }
        let axis = Axis::new(x)?;
        let m = node_slopes(axis.points(), &f);
        Ok(Self { axis, f, m })
    }

    /// The axis.
    pub fn axis(&self) -> &Axis {
        &self.axis
    }

    /// (value, d/dx) at `x`, or `None` outside the axis or next to a missing sample.
    #[inline]
    pub fn eval(&self, x: f64) -> Option<(f64, f64)> {
        let (i, t) = self.axis.locate(x)?;
        let (v, d) = hermite(
            t,
            self.axis.width(i),
            self.f[i],
            self.m[i],
            self.f[i + 1],
            self.m[i + 1],
        );
        (v.is_finite() && d.is_finite()).then_some((v, d))
    }
}

/// A 2-D C¹ bicubic Hermite interpolant on a rectilinear grid; NaN marks missing entries.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid2 {
    ax: Axis,
    ay: Axis,
    /// Per node: [f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y], row-major with index i·ny + j.
    node: Vec<[f64; 4]>,
    /// Per cell (i·(ny−1) + j): the bicubic in power form on the unit cell
    /// ([`bicubic_power_coefficients`] of its corners), formed once here so that an
    /// evaluation is about 30 multiply-adds by Horner's rule; non-finite where a corner is
    /// missing.
    coef: Vec<[f64; 16]>,
}

/// Node slopes along x of `vals[i * ny + j]` (each column j by [`node_slopes`]); all NaN if
/// `vals` is not `x.len() · ny` long.
pub fn slopes_along_x(x: &[f64], ny: usize, vals: &[f64]) -> Vec<f64> {
    let mut out = vec![f64::NAN; vals.len()];
    if ny > 0 && vals.len() == x.len() * ny {
        for j in 0..ny {
            node_slopes_strided(x, &vals[j..], ny, &mut out[j..]);
        }
    }
    out
}

/// Node slopes along y of `vals[i * ny + j]` (each row i by [`node_slopes`]); all NaN if
/// `vals` is not a whole number of rows of `y.len()`.
pub fn slopes_along_y(y: &[f64], vals: &[f64]) -> Vec<f64> {
    let mut out = vec![f64::NAN; vals.len()];
    if y.is_empty() || !vals.len().is_multiple_of(y.len()) {
        return out;
    }
    for (row, o) in vals
        .chunks_exact(y.len())
        .zip(out.chunks_exact_mut(y.len()))
    {
        node_slopes_strided(y, row, 1, o);
    }
    out
}

/// The Hermite data `[f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y]` of one node. A node whose value exists but
/// whose cross-derivative could not be formed (an isolated column) gets a zero
/// cross-derivative rather than a hole.
#[inline]
pub fn hermite_node(f: f64, fx: f64, fy: f64, fxy: f64) -> [f64; 4] {
    let c = if f.is_nan() || !fxy.is_nan() {
        fxy
    } else {
        0.0
    };
    [f, fx, fy, c]
}

/// The cross-derivative ∂²f/∂x∂y at the nodes from node slopes `fx` = ∂f/∂x and `fy` = ∂f/∂y
/// (layout `[i * ny + j]`): the mean of ∂(fx)/∂y and ∂(fy)/∂x by the three-point formula,
/// either one where the other cannot be formed, NaN where neither can.
pub fn cross_derivative_from_slopes(x: &[f64], y: &[f64], fx: &[f64], fy: &[f64]) -> Vec<f64> {
    let a = slopes_along_y(y, fx);
    let b = slopes_along_x(x, y.len(), fy);
    a.iter()
        .zip(&b)
        .map(|(p, q)| match (p.is_nan(), q.is_nan()) {
            (false, false) => 0.5 * (p + q),
            (false, true) => *p,
            (true, false) => *q,
            (true, true) => f64::NAN,
        })
        .collect()
}

impl Grid2 {
    /// Builds the interpolant of `values[i * ny + j] = f(x[i], y[j])`.
    pub fn new(x: Vec<f64>, y: Vec<f64>, values: Vec<f64>) -> Result<Self, InterpError> {
        let (nx, ny) = (x.len(), y.len());
        if values.len() != nx * ny {
            return Err(InterpError::Shape {
                expected: nx * ny,
                got: values.len(),
            });
        }
        let ax = Axis::new(x)?;
        let ay = Axis::new(y)?;
        let fx = slopes_along_x(ax.points(), ny, &values);
        let fy = slopes_along_y(ay.points(), &values);
        let fxy = slopes_along_y(ay.points(), &fx);
        Ok(Self::from_node_data(ax, ay, &values, &fx, &fy, &fxy))
    }

    /// Builds the interpolant of `values` with the given node slopes `fx` = ∂f/∂x and
    /// `fy` = ∂f/∂y (same layout), e.g. a function's own partials; the cross-derivative is
    /// the mean of ∂(fx)/∂y and ∂(fy)/∂x by the three-point formula (either one where the
    /// other cannot be formed).
    pub fn with_slopes(
        x: Vec<f64>,
        y: Vec<f64>,
        values: Vec<f64>,
        fx: Vec<f64>,
        fy: Vec<f64>,
    ) -> Result<Self, InterpError> {
        let (nx, ny) = (x.len(), y.len());
        if let Some(got) = [values.len(), fx.len(), fy.len()]
            .into_iter()
            .find(|&l| l != nx * ny)
        {
            return Err(InterpError::Shape {
                expected: nx * ny,
                got,
            });
        }
        let ax = Axis::new(x)?;
        let ay = Axis::new(y)?;
        let fxy = cross_derivative_from_slopes(ax.points(), ay.points(), &fx, &fy);
        Ok(Self::from_node_data(ax, ay, &values, &fx, &fy, &fxy))
    }

    /// The node data and the per-cell power form from values, slopes and cross-derivatives.
    fn from_node_data(
        ax: Axis,
        ay: Axis,
        values: &[f64],
        fx: &[f64],
        fy: &[f64],
        fxy: &[f64],
    ) -> Self {
        let (nx, ny) = (ax.len(), ay.len());
        let node = (0..nx * ny)
            .map(|k| hermite_node(values[k], fx[k], fy[k], fxy[k]))
            .collect::<Vec<[f64; 4]>>();
        let (xs, ys) = (ax.points(), ay.points());
        let mut coef = Vec::with_capacity((nx - 1) * (ny - 1));
        for i in 0..nx - 1 {
            for j in 0..ny - 1 {
                let corner = [
                    node[i * ny + j],
                    node[i * ny + j + 1],
                    node[(i + 1) * ny + j],
                    node[(i + 1) * ny + j + 1],
                ];
                coef.push(bicubic_power_coefficients(
                    &corner,
                    xs[i + 1] - xs[i],
                    ys[j + 1] - ys[j],
                ));
            }
        }
        Self { ax, ay, node, coef }
    }

    /// The x axis.
    pub fn x_axis(&self) -> &Axis {
        &self.ax
    }

    /// The y axis.
    pub fn y_axis(&self) -> &Axis {
        &self.ay
    }

    /// The tabulated value at node (i, j) (NaN if missing).
    pub fn node_value(&self, i: usize, j: usize) -> f64 {
        self.node[i * self.ay.len() + j][0]
    }

    /// (f, ∂f/∂x, ∂f/∂y) at (x, y), or `None` outside the grid or in a cell with a
    /// missing corner.
    #[inline]
    pub fn eval(&self, x: f64, y: f64) -> Option<(f64, f64, f64)> {
        let (i, tx) = self.ax.locate(x)?;
        let (j, ty) = self.ay.locate(y)?;
        self.eval_cell(i, j, tx, ty)
    }

    /// As [`Grid2::eval`] in cell (`i`, `j`) at the cell coordinates `tx`, `ty` ∈ [0, 1], for
    /// callers that locate the cell themselves (a uniform grid); `None` for a cell index
    /// outside the grid or a cell with a missing corner.
    #[inline]
    pub fn eval_cell(&self, i: usize, j: usize, tx: f64, ty: f64) -> Option<(f64, f64, f64)> {
        let (nx, ny) = (self.ax.len(), self.ay.len());
        if i + 1 >= nx || j + 1 >= ny {
            return None;
        }
        let a = self.coef.get(i * (ny - 1) + j)?;
        // Nested: g_m = Σ_n a_mn t_y^n and h_m = ∂g_m/∂t_y by Horner's rule, then the same in
        // t_x.
        let g = |m: usize| ((a[4 * m + 3] * ty + a[4 * m + 2]) * ty + a[4 * m + 1]) * ty + a[4 * m];
        let h = |m: usize| (3.0 * a[4 * m + 3] * ty + 2.0 * a[4 * m + 2]) * ty + a[4 * m + 1];
        let (g0, g1, g2, g3) = (g(0), g(1), g(2), g(3));
        let f = ((g3 * tx + g2) * tx + g1) * tx + g0;
        let dfdx = ((3.0 * g3 * tx + 2.0 * g2) * tx + g1) / self.ax.width(i);
        let dfdy = (((h(3) * tx + h(2)) * tx + h(1)) * tx + h(0)) / self.ay.width(j);
        (f.is_finite() && dfdx.is_finite() && dfdy.is_finite()).then_some((f, dfdx, dfdy))
    }

    /// The value alone of [`Grid2::eval_cell`].
    #[inline]
    pub fn value_in_cell(&self, i: usize, j: usize, tx: f64, ty: f64) -> Option<f64> {
        let ny = self.ay.len();
        if i + 1 >= self.ax.len() || j + 1 >= ny {
            return None;
        }
        let a = self.coef.get(i * (ny - 1) + j)?;
        let g = |m: usize| ((a[4 * m + 3] * ty + a[4 * m + 2]) * ty + a[4 * m + 1]) * ty + a[4 * m];
        let f = ((g(3) * tx + g(2)) * tx + g(1)) * tx + g(0);
        f.is_finite().then_some(f)
    }

    /// [`Grid2::eval`] from the Hermite node data directly (the reference the power form is
    /// tested against).
    #[cfg(test)]
    fn eval_hermite(&self, x: f64, y: f64) -> Option<(f64, f64, f64)> {
        let (i, tx) = self.ax.locate(x)?;
        let (j, ty) = self.ay.locate(y)?;
        let ny = self.ay.len();
        let hx = self.ax.width(i);
        let hy = self.ay.width(j);
        // Along y at the two x-nodes: value, ∂y; and ∂x, ∂x∂y.
        let mut g = [0.0; 2];
        let mut gy = [0.0; 2];
        let mut gx = [0.0; 2];
        let mut gxy = [0.0; 2];
        for a in 0..2 {
            let n0 = &self.node[(i + a) * ny + j];
            let n1 = &self.node[(i + a) * ny + j + 1];
            let (v, dv) = hermite(ty, hy, n0[0], n0[2], n1[0], n1[2]);
            let (w, dw) = hermite(ty, hy, n0[1], n0[3], n1[1], n1[3]);
            g[a] = v;
            gy[a] = dv;
            gx[a] = w;
            gxy[a] = dw;
        }
        let (f, dfdx) = hermite(tx, hx, g[0], gx[0], g[1], gx[1]);
        let (dfdy, _) = hermite(tx, hx, gy[0], gxy[0], gy[1], gxy[1]);
        (f.is_finite() && dfdx.is_finite() && dfdy.is_finite()).then_some((f, dfdx, dfdy))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn reproduces_nodes_and_cubics_exactly_on_uniform_grids() {
        // A quadratic is reproduced exactly by the three-point slopes (interior nodes).
        let x: Vec<f64> = (0..11).map(|i| i as f64 * 0.3).collect();
        let f: Vec<f64> = x.iter().map(|v| 1.0 + 2.0 * v - 0.5 * v * v).collect();
        let h = Hermite1::new(x.clone(), f.clone()).unwrap();
        for (xi, fi) in x.iter().zip(&f) {
            assert_relative_eq!(h.eval(*xi).unwrap().0, *fi, epsilon = 1e-12);
        }
        let (v, d) = h.eval(1.35).unwrap();
        assert_relative_eq!(v, 1.0 + 2.7 - 0.5 * 1.35 * 1.35, epsilon = 1e-12);
        assert_relative_eq!(d, 2.0 - 1.35, epsilon = 1e-12);
        assert!(h.eval(-0.1).is_none());
        assert!(h.eval(f64::NAN).is_none());
    }

    #[test]
    fn power_form_agrees_with_the_hermite_form_and_its_holes() {
        // Non-uniform axes (the starting-cell table) and a missing node.
        let x: Vec<f64> = vec![1.0, 1.3, 1.45, 2.0, 2.05, 2.6, 3.4];
        let y: Vec<f64> = vec![-2.0, -1.0, -0.7, 0.0, 0.9, 1.0, 2.5];
        let mut vals: Vec<f64> = x
            .iter()
            .flat_map(|a| {
                y.iter()
                    .map(move |b| (1.3 * a).sin() * (0.7 * b).cos() + a * b)
            })
            .collect();
        vals[3 * y.len() + 4] = f64::NAN;
        let g = Grid2::new(x, y, vals).unwrap();
        let (mut inside, mut holes) = (0, 0);
        for ia in 0..=60 {
            for ib in 0..=60 {
                let (a, b) = (1.0 + 2.4 * ia as f64 / 60.0, -2.0 + 4.5 * ib as f64 / 60.0);
                match (g.eval(a, b), g.eval_hermite(a, b)) {
                    (Some(p), Some(h)) => {
                        inside += 1;
                        assert_relative_eq!(p.0, h.0, epsilon = 1e-13, max_relative = 1e-13);
                        assert_relative_eq!(p.1, h.1, epsilon = 1e-11, max_relative = 1e-12);
                        assert_relative_eq!(p.2, h.2, epsilon = 1e-11, max_relative = 1e-12);
                    }
                    (None, None) => holes += 1,
                    (p, h) => panic!("coverage differs at ({a}, {b}): {p:?} vs {h:?}"),
                }
            }
        }
        assert!(inside > 3000 && holes > 50, "{inside} {holes}");
    }

    #[test]
    fn non_uniform_locate_finds_the_cell_a_binary_search_finds() {
        let pts: Vec<f64> = vec![0.0, 0.001, 0.5, 0.51, 0.52, 2.0, 7.0, 7.0001, 9.0];
        let axis = Axis::new(pts.clone()).unwrap();
        let n = pts.len();
        let mut probes: Vec<f64> = (0..=9000).map(|k| k as f64 * 1e-3).collect();
        probes.extend(pts.iter().copied());
        probes.extend(pts.iter().map(|p| p - 1e-15));
        probes.extend(pts.iter().map(|p| p + 1e-15));
        for x in probes {
            let want = (0.0..=9.0)
                .contains(&x)
                .then(|| pts.partition_point(|&p| p <= x).clamp(1, n - 1) - 1);
            assert_eq!(axis.locate(x).map(|(i, _)| i), want, "at {x}");
        }
        assert!(axis.locate(9.0 + 1e-9).is_none() && axis.locate(f64::NAN).is_none());
    }

    #[test]
    fn bicubic_reproduces_a_biquadratic_and_its_gradient() {
        let x: Vec<f64> = (0..8).map(|i| i as f64 * 0.5).collect();
        let y: Vec<f64> = vec![0.0, 0.1, 0.3, 0.6, 1.0, 1.5];
        let fun = |a: f64, b: f64| 0.3 * a * a + a * b - 2.0 * b * b + b;
        let vals: Vec<f64> = x
            .iter()
            .flat_map(|a| y.iter().map(move |b| fun(*a, *b)))
            .collect();
        let g = Grid2::new(x, y, vals).unwrap();
        let (a, b) = (1.7, 0.45);
        let (f, fx, fy) = g.eval(a, b).unwrap();
        assert_relative_eq!(f, fun(a, b), epsilon = 1e-10);
        assert_relative_eq!(fx, 0.6 * a + b, epsilon = 1e-10);
        assert_relative_eq!(fy, a - 4.0 * b + 1.0, epsilon = 1e-10);
    }

    #[test]
    fn missing_corner_makes_the_cell_unavailable() {
        let x = vec![0.0, 1.0, 2.0];
        let y = vec![0.0, 1.0, 2.0];
        let mut vals = vec![1.0; 9];
        vals[8] = f64::NAN;
        let g = Grid2::new(x, y, vals).unwrap();
        assert!(g.eval(0.5, 0.5).is_some());
        assert!(g.eval(1.5, 1.5).is_none());
    }

    #[test]
    fn bad_axes_are_rejected() {
        assert!(Axis::new(vec![0.0]).is_err());
        assert!(Axis::new(vec![0.0, 0.0]).is_err());
        assert!(Axis::new(vec![0.0, f64::NAN]).is_err());
        assert!(Grid2::new(vec![0.0, 1.0], vec![0.0, 1.0], vec![1.0; 3]).is_err());
    }
}
