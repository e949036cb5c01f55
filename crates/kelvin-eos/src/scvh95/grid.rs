//! A fused multi-field bicubic Hermite interpolant.
//!
//! Same scheme as [`kelvin_api::math::Grid2`] (three-point node slopes, one-sided at edges and
//! next to missing entries, cross-derivatives from the same formula, tensor-product cubic
//! Hermite: C¹), but all fields of one table share a single cell lookup and one set of basis
//! weights. One SCvH evaluation needs 13 fields per species; thirteen separate `Grid2` calls
//! would repeat the lookup and the basis 13 times. The equality with `Grid2` is checked in a
//! unit test below. (`kelvin_api` keeps its node-slope routine private, so it is repeated here.)

use kelvin_api::math::{Axis, InterpError};

/// Node slopes of `f` on `x` — the three-point formula of `kelvin_api::math::interp`.
fn node_slopes(x: &[f64], f: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| {
            if f[i].is_nan() {
                return f64::NAN;
            }
            let left = (i > 0 && !f[i - 1].is_nan()).then(|| i - 1);
            let right = (i + 1 < n && !f[i + 1].is_nan()).then_some(i + 1);
            match (left, right) {
                (Some(l), Some(r)) => {
                    let h0 = x[i] - x[l];
                    let h1 = x[r] - x[i];
                    (h0 * h0 * f[r] - h1 * h1 * f[l] + (h1 * h1 - h0 * h0) * f[i])
                        / (h0 * h1 * (h0 + h1))
                }
                (Some(l), None) => (f[i] - f[l]) / (x[i] - x[l]),
                (None, Some(r)) => (f[r] - f[i]) / (x[r] - x[i]),
                (None, None) => f64::NAN,
            }
        })
        .collect()
}

/// Node slopes of every field along x (`dir = 0`) or y (`dir = 1`); `vals[i * ny + j]`.
pub(crate) fn slopes_2d(x: &[f64], y: &[f64], vals: &[f64], dir: usize) -> Vec<f64> {
    let (nx, ny) = (x.len(), y.len());
    let mut out = vec![f64::NAN; nx * ny];
    if dir == 0 {
        for j in 0..ny {
            let col: Vec<f64> = (0..nx).map(|i| vals[i * ny + j]).collect();
            for (i, s) in node_slopes(x, &col).into_iter().enumerate() {
                out[i * ny + j] = s;
            }
        }
    } else {
        for i in 0..nx {
            let row = &vals[i * ny..(i + 1) * ny];
            out[i * ny..(i + 1) * ny].copy_from_slice(&node_slopes(y, row));
        }
    }
    out
}

/// One field to build: values and, optionally, tabulated node slopes (∂/∂x, ∂/∂y).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FieldSpec<'a> {
    /// Values, `[i * ny + j]`.
    pub values: &'a [f64],
    /// Node slopes along x and y, same layout.
    pub slopes: Option<(&'a [f64], &'a [f64])>,
}

/// K fields on one rectilinear grid, C¹ bicubic Hermite; NaN marks missing entries.
#[derive(Debug, Clone)]
pub(crate) struct MultiGrid {
    ax: Axis,
    ay: Axis,
    k: usize,
    /// Per node, per field: [f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y]; index ((i·ny + j)·k + field)·4.
    node: Vec<f64>,
    /// Per cell (i·(ny−1) + j): all four corners present in every field.
    cell_ok: Vec<bool>,
}

/// Values and gradients of all fields at one point.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample<const K: usize> {
    /// Values.
    pub f: [f64; K],
    /// ∂/∂x.
    pub fx: [f64; K],
    /// ∂/∂y.
    pub fy: [f64; K],
}

impl MultiGrid {
    /// Builds from `fields[k][i * ny + j]`, node slopes from the three-point formula.
    #[cfg(test)]
    pub(crate) fn new(x: Vec<f64>, y: Vec<f64>, fields: &[Vec<f64>]) -> Result<Self, InterpError> {
        let spec: Vec<FieldSpec> = fields
            .iter()
            .map(|f| FieldSpec {
                values: f,
                slopes: None,
            })
            .collect();
        Self::with_slopes(x, y, &spec)
    }

    /// Builds from field values and, where known, their node slopes (∂/∂x, ∂/∂y): a field
    /// with tabulated derivatives is then interpolated in the Hermite sense with those
    /// derivatives; its cross-derivative is the average of ∂/∂y of the x-slopes and ∂/∂x of
    /// the y-slopes by the three-point formula.
    pub(crate) fn with_slopes(
        x: Vec<f64>,
        y: Vec<f64>,
        fields: &[FieldSpec<'_>],
    ) -> Result<Self, InterpError> {
        let (nx, ny) = (x.len(), y.len());
        for f in fields {
            let lens = [
                Some(f.values.len()),
                f.slopes.map(|s| s.0.len()),
                f.slopes.map(|s| s.1.len()),
            ];
            if let Some(got) = lens.into_iter().flatten().find(|&l| l != nx * ny) {
                return Err(InterpError::Shape {
                    expected: nx * ny,
                    got,
                });
            }
        }
        let ax = Axis::new(x)?;
        let ay = Axis::new(y)?;
        let k = fields.len();
        let mut node = vec![f64::NAN; nx * ny * k * 4];
        for (fi, spec) in fields.iter().enumerate() {
            let vals = spec.values;
            let (fx, fy, fxy) = match spec.slopes {
                None => {
                    let fx = slopes_2d(ax.points(), ay.points(), vals, 0);
                    let fy = slopes_2d(ax.points(), ay.points(), vals, 1);
                    let fxy = slopes_2d(ax.points(), ay.points(), &fx, 1);
                    (fx, fy, fxy)
                }
                Some((gx, gy)) => {
                    let a = slopes_2d(ax.points(), ay.points(), gx, 1);
                    let b = slopes_2d(ax.points(), ay.points(), gy, 0);
                    let fxy = a
                        .iter()
                        .zip(&b)
                        .map(|(p, q)| match (p.is_nan(), q.is_nan()) {
                            (false, false) => 0.5 * (p + q),
                            (false, true) => *p,
                            (true, false) => *q,
                            (true, true) => f64::NAN,
                        })
                        .collect();
                    (gx.to_vec(), gy.to_vec(), fxy)
                }
            };
            for n in 0..nx * ny {
                let v = vals[n];
                // As Grid2: an existing node whose cross-derivative cannot be formed gets 0.
                let c = if v.is_nan() || !fxy[n].is_nan() {
                    fxy[n]
                } else {
                    0.0
                };
                let b = (n * k + fi) * 4;
                node[b] = v;
                node[b + 1] = fx[n];
                node[b + 2] = fy[n];
                node[b + 3] = c;
            }
        }
        let mut cell_ok = vec![false; (nx - 1) * (ny - 1)];
        for i in 0..nx - 1 {
            for j in 0..ny - 1 {
                let corners = [
                    i * ny + j,
                    i * ny + j + 1,
                    (i + 1) * ny + j,
                    (i + 1) * ny + j + 1,
                ];
                cell_ok[i * (ny - 1) + j] = corners.iter().all(|&n| {
                    node[n * k * 4..(n + 1) * k * 4]
                        .iter()
                        .all(|v| v.is_finite())
                });
            }
        }
        Ok(Self {
            ax,
            ay,
            k,
            node,
            cell_ok,
        })
    }

    /// All K fields at (x, y), or `None` outside the grid or in a cell with a missing corner.
    /// `K` must equal the number of fields the grid was built with.
    #[inline]
    pub(crate) fn eval<const K: usize>(&self, x: f64, y: f64) -> Option<Sample<K>> {
        if K != self.k {
            return None;
        }
        let (i, tx) = self.ax.locate(x)?;
        let (j, ty) = self.ay.locate(y)?;
        let ny = self.ay.len();
        if !self.cell_ok[i * (ny - 1) + j] {
            return None;
        }
        let xs = self.ax.points();
        let ys = self.ay.points();
        let hx = xs[i + 1] - xs[i];
        let hy = ys[j + 1] - ys[j];
        let (bx, dbx) = basis(tx, hx);
        let (by, dby) = basis(ty, hy);
        // Weights for the 16 node numbers [corner a (x) b (y)][f, fx, fy, fxy].
        let mut wv = [0.0; 16];
        let mut wx = [0.0; 16];
        let mut wy = [0.0; 16];
        for a in 0..2 {
            for b in 0..2 {
                let c = (a * 2 + b) * 4;
                // f: value basis in x and y; fx: slope basis in x; fy: slope basis in y.
                let (vx, sx) = (bx[a], bx[2 + a]);
                let (vy, sy) = (by[b], by[2 + b]);
                let (dvx, dsx) = (dbx[a], dbx[2 + a]);
                let (dvy, dsy) = (dby[b], dby[2 + b]);
                wv[c] = vx * vy;
                wv[c + 1] = sx * vy;
                wv[c + 2] = vx * sy;
                wv[c + 3] = sx * sy;
                wx[c] = dvx * vy;
                wx[c + 1] = dsx * vy;
                wx[c + 2] = dvx * sy;
                wx[c + 3] = dsx * sy;
                wy[c] = vx * dvy;
                wy[c + 1] = sx * dvy;
                wy[c + 2] = vx * dsy;
                wy[c + 3] = sx * dsy;
            }
        }
        let base = |a: usize, b: usize| ((i + a) * ny + j + b) * K * 4;
        let corners = [base(0, 0), base(0, 1), base(1, 0), base(1, 1)];
        let mut out = Sample {
            f: [0.0; K],
            fx: [0.0; K],
            fy: [0.0; K],
        };
        for fi in 0..K {
            let (mut f, mut fx, mut fy) = (0.0, 0.0, 0.0);
            for (ci, &cb) in corners.iter().enumerate() {
                let nd = &self.node[cb + fi * 4..cb + fi * 4 + 4];
                for (c, &v) in nd.iter().enumerate() {
                    let w = ci * 4 + c;
                    f += wv[w] * v;
                    fx += wx[w] * v;
                    fy += wy[w] * v;
                }
            }
            out.f[fi] = f;
            out.fx[fi] = fx;
            out.fy[fi] = fy;
        }
        Some(out)
    }
}

/// Cubic Hermite basis on a cell of width `h` at `t` ∈ [0, 1]: values
/// `[h00, h01, h·h10, h·h11]` (weights of f0, f1, m0, m1) and their x-derivatives.
#[inline]
fn basis(t: f64, h: f64) -> ([f64; 4], [f64; 4]) {
    let t2 = t * t;
    let t3 = t2 * t;
    let v = [
        2.0 * t3 - 3.0 * t2 + 1.0,
        -2.0 * t3 + 3.0 * t2,
        h * (t3 - 2.0 * t2 + t),
        h * (t3 - t2),
    ];
    let d = [
        (6.0 * t2 - 6.0 * t) / h,
        (-6.0 * t2 + 6.0 * t) / h,
        3.0 * t2 - 4.0 * t + 1.0,
        3.0 * t2 - 2.0 * t,
    ];
    (v, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use kelvin_api::math::Grid2;

    #[test]
    fn agrees_with_kelvin_api_grid2_including_ragged_nan_edge() {
        let x: Vec<f64> = (0..7).map(|i| 2.1 + 0.08 * i as f64).collect();
        let y: Vec<f64> = (0..9).map(|j| 4.0 + 0.2 * j as f64).collect();
        let mut v = Vec::new();
        for (i, a) in x.iter().enumerate() {
            for (j, b) in y.iter().enumerate() {
                // ragged edge: isotherm i has 5 + i/2 points
                v.push(if j < 5 + i / 2 {
                    (a * 1.7).sin() * b.cos() + a * b * b
                } else {
                    f64::NAN
                });
            }
        }
        let w: Vec<f64> = v.iter().map(|q| 2.0 * q + 1.0).collect();
        let g = Grid2::new(x.clone(), y.clone(), v.clone()).unwrap();
        let m = MultiGrid::new(x, y, &[v, w]).unwrap();
        let mut n = 0;
        for a in [2.1, 2.13, 2.2, 2.3441, 2.5, 2.58] {
            for b in [4.0, 4.05, 4.33, 4.6, 4.99, 5.2, 5.55] {
                let r = g.eval(a, b);
                let s = m.eval::<2>(a, b);
                assert_eq!(r.is_some(), s.is_some(), "coverage at {a} {b}");
                if let (Some((f, fx, fy)), Some(s)) = (r, s) {
                    n += 1;
                    assert!((f - s.f[0]).abs() < 1e-12 * f.abs().max(1.0));
                    assert!((fx - s.fx[0]).abs() < 1e-10 * fx.abs().max(1.0));
                    assert!((fy - s.fy[0]).abs() < 1e-10 * fy.abs().max(1.0));
                    assert!((2.0 * f + 1.0 - s.f[1]).abs() < 1e-11 * f.abs().max(1.0));
                }
            }
        }
        assert!(n > 20);
    }
}
