//! A fused multi-field bicubic Hermite interpolant.
//!
//! Same scheme as [`kelvin_api::math::Grid2`] (three-point node slopes, one-sided at edges and
//! next to missing entries, cross-derivatives from the same formula, tensor-product cubic
//! Hermite: C¹), but all fields of one table (or of several tables on one grid) share a single
//! cell lookup and one set of weights. One SCvH evaluation needs 13 fields per species.
//!
//! For speed the Hermite data are converted once, at build time, to the power form of the
//! bicubic on each cell (16 coefficients per field and cell, stored fields-innermost in
//! chunks of four), so an evaluation is a sweep of fused multiply-adds over one contiguous
//! block, run with AVX2 + FMA where the CPU has them. This stores each node's data in the
//! four cells around it (≈ 13 MB for the SCvH tables instead of ≈ 3 MB). The equality with
//! `Grid2` (and the exact reproduction of Hermite data) is checked in unit tests below.
//! Node slopes come from [`kelvin_api::math::node_slopes`].

use kelvin_api::math::{
    bicubic_power_coefficients, cross_derivative_from_slopes, node_slopes, Axis, InterpError,
};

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

/// Fields are stored and evaluated in chunks of this many (one 256-bit vector of `f64`).
pub(crate) const LANES: usize = 4;

/// One chunk of [`LANES`] fields of one cell: the 16 coefficients `[m·4 + n]` of
/// Σ a_mn t_x^m t_y^n, each for the chunk's fields side by side.
type Chunk = [[f64; LANES]; 16];

/// `4·NCH` fields on one rectilinear grid, C¹ bicubic Hermite; NaN marks missing entries.
/// The first `4·NCHD` fields are evaluated with their gradient, the others as values only.
/// Fields may be split into groups (e.g. the species of tables sharing one grid), each with
/// its own coverage.
///
/// Storage: per cell, the bicubic in power form on the unit cell,
/// f(t_x, t_y) = Σ_{m,n=0..3} a_mn t_x^m t_y^n with t = (x − x_i)/h, its 16 coefficients
/// formed once at build time from the Hermite node data (values, slopes, cross-derivatives)
/// and laid out fields-innermost, so an evaluation is 16 (value) + 2 × 12 (gradient)
/// fused multiply-adds per field over one contiguous block. The interpolant is exactly the
/// Hermite one of [`kelvin_api::math::Grid2`] (same node slopes), up to rounding.
#[derive(Debug, Clone)]
pub(crate) struct MultiGrid<const NCH: usize, const NCHD: usize> {
    ax: Axis,
    ay: Axis,
    /// Per cell (i·(ny−1) + j): bit g set when all four corners of every field of group g
    /// are present.
    cell_ok: Vec<u8>,
    /// Per cell: index of its first chunk in `coef` (meaningful where `cell_ok` ≠ 0).
    cell_block: Vec<u32>,
    /// The chunks of the cells with some coverage, `NCH` consecutive ones per cell.
    coef: Vec<Chunk>,
}

/// Values of all fields and gradients of the first `4·NCHD` fields at one point; field `k`
/// is `[k / 4][k % 4]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample<const NCH: usize, const NCHD: usize> {
    /// Values.
    pub f: [[f64; LANES]; NCH],
    /// ∂/∂x.
    pub fx: [[f64; LANES]; NCHD],
    /// ∂/∂y.
    pub fy: [[f64; LANES]; NCHD],
}

impl<const NCH: usize, const NCHD: usize> Default for Sample<NCH, NCHD> {
    fn default() -> Self {
        Self {
            f: [[0.0; LANES]; NCH],
            fx: [[0.0; LANES]; NCHD],
            fy: [[0.0; LANES]; NCHD],
        }
    }
}

impl<const NCH: usize, const NCHD: usize> MultiGrid<NCH, NCHD> {
    /// Number of fields.
    const K: usize = NCH * LANES;

    /// Builds from `fields[k][i * ny + j]`, node slopes from the three-point formula, one
    /// group; fields beyond `fields.len()` (padding) are zero.
    #[cfg(test)]
    pub(crate) fn new(x: Vec<f64>, y: Vec<f64>, fields: &[Vec<f64>]) -> Result<Self, InterpError> {
        let spec: Vec<FieldSpec> = fields
            .iter()
            .map(|f| FieldSpec {
                values: f,
                slopes: None,
            })
            .collect();
        Self::with_slopes(x, y, &spec, &vec![0; fields.len()])
    }

    /// Builds from field values and, where known, their node slopes (∂/∂x, ∂/∂y): a field
    /// with tabulated derivatives is then interpolated in the Hermite sense with those
    /// derivatives; its cross-derivative is the average of ∂/∂y of the x-slopes and ∂/∂x of
    /// the y-slopes by the three-point formula. `group[k]` (< 8) is the coverage group of
    /// field k. Fewer than `4·NCH` fields may be given: the rest are zero padding.
    pub(crate) fn with_slopes(
        x: Vec<f64>,
        y: Vec<f64>,
        fields: &[FieldSpec<'_>],
        group: &[u8],
    ) -> Result<Self, InterpError> {
        let (nx, ny) = (x.len(), y.len());
        let nf = fields.len();
        if nf > Self::K || group.len() != nf || NCHD > NCH || group.iter().any(|&g| g >= 8) {
            return Err(InterpError::Shape {
                expected: Self::K,
                got: nf,
            });
        }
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
        // Hermite node data per field: [f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y] at node n, index n·4 + c.
        let mut node = vec![[0.0; 4]; 0];
        let mut nodes = Vec::with_capacity(nf);
        for spec in fields {
            let vals = spec.values;
            let (fx, fy, fxy) = match spec.slopes {
                None => {
                    let fx = slopes_2d(ax.points(), ay.points(), vals, 0);
                    let fy = slopes_2d(ax.points(), ay.points(), vals, 1);
                    let fxy = slopes_2d(ax.points(), ay.points(), &fx, 1);
                    (fx, fy, fxy)
                }
                Some((gx, gy)) => {
                    let fxy = cross_derivative_from_slopes(ax.points(), ay.points(), gx, gy);
                    (gx.to_vec(), gy.to_vec(), fxy)
                }
            };
            node.clear();
            for n in 0..nx * ny {
                let v = vals[n];
                // As Grid2: an existing node whose cross-derivative cannot be formed gets 0.
                let c = if v.is_nan() || !fxy[n].is_nan() {
                    fxy[n]
                } else {
                    0.0
                };
                node.push([v, fx[n], fy[n], c]);
            }
            nodes.push(node.clone());
        }
        let used = group.iter().fold(0u8, |m, &g| m | (1 << g));
        let xs = ax.points();
        let ys = ay.points();
        let mut cell_ok = vec![0u8; (nx - 1) * (ny - 1)];
        let mut cell_block = vec![u32::MAX; (nx - 1) * (ny - 1)];
        let mut coef = Vec::with_capacity((nx - 1) * (ny - 1) * NCH);
        for i in 0..nx - 1 {
            for j in 0..ny - 1 {
                let corners = [
                    i * ny + j,
                    i * ny + j + 1,
                    (i + 1) * ny + j,
                    (i + 1) * ny + j + 1,
                ];
                let mut bad = 0u8;
                for (fi, nd) in nodes.iter().enumerate() {
                    if corners
                        .iter()
                        .any(|&n| nd[n].iter().any(|v| !v.is_finite()))
                    {
                        bad |= 1 << group[fi];
                    }
                }
                let cell = i * (ny - 1) + j;
                cell_ok[cell] = used & !bad;
                if cell_ok[cell] == 0 {
                    continue;
                }
                cell_block[cell] = u32::try_from(coef.len()).map_err(|_| InterpError::Shape {
                    expected: u32::MAX as usize,
                    got: coef.len(),
                })?;
                let (hx, hy) = (xs[i + 1] - xs[i], ys[j + 1] - ys[j]);
                let base = coef.len();
                coef.resize(base + NCH, [[0.0; LANES]; 16]);
                let block = &mut coef[base..];
                for (fi, nd) in nodes.iter().enumerate() {
                    let a = bicubic_power_coefficients(&corners.map(|n| nd[n]), hx, hy);
                    for (k, &v) in a.iter().enumerate() {
                        block[fi / LANES][k][fi % LANES] = v;
                    }
                }
            }
        }
        coef.shrink_to_fit();
        Ok(Self {
            ax,
            ay,
            cell_ok,
            cell_block,
            coef,
        })
    }

    /// All fields at (x, y) into `out`; returns the groups (bit mask) whose cell is complete,
    /// or `None` outside the grid. Fields of groups not in the mask are left unspecified.
    #[inline]
    pub(crate) fn eval(&self, x: f64, y: f64, out: &mut Sample<NCH, NCHD>) -> Option<u8> {
        let (i, tx) = self.ax.locate(x)?;
        let (j, ty) = self.ay.locate(y)?;
        self.eval_cell(i, j, tx, ty, out)
    }

    /// As [`Self::eval`] in cell (`i`, `j`) at the cell coordinates `tx`, `ty` ∈ [0, 1], for
    /// callers that locate the cell themselves (a uniform grid); `None` for a cell index
    /// outside the grid.
    #[inline]
    pub(crate) fn eval_cell(
        &self,
        i: usize,
        j: usize,
        tx: f64,
        ty: f64,
        out: &mut Sample<NCH, NCHD>,
    ) -> Option<u8> {
        let ny = self.ay.len();
        if j + 1 >= ny {
            return None;
        }
        let cell = i * (ny - 1) + j;
        let ok = *self.cell_ok.get(cell)?;
        if ok == 0 {
            return Some(0);
        }
        let b = *self.cell_block.get(cell)? as usize;
        let chunks: &[Chunk; NCH] = self.coef.get(b..b + NCH)?.try_into().ok()?;
        let xs = self.ax.points();
        let ys = self.ay.points();
        let hx = xs[i + 1] - xs[i];
        let hy = ys[j + 1] - ys[j];
        accumulate([tx, 1.0 / hx, ty, 1.0 / hy], chunks, out);
        Some(ok)
    }
}

/// The bicubic of one cell at (`tx`, `ty`) for every field, with the fastest kernel the CPU
/// offers (see [`accumulate_portable`]).
#[inline]
fn accumulate<const NCH: usize, const NCHD: usize>(
    at: [f64; 4],
    chunks: &[Chunk; NCH],
    out: &mut Sample<NCH, NCHD>,
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU supports AVX2 and FMA (checked just above), the only
            // requirement of a `#[target_feature(enable = "avx2,fma")]` function. The kernel
            // is the same safe Rust code as the portable one: `mul_add` is an exactly
            // rounded fused multiply-add on every path, so the results are bit-for-bit
            // those of the portable kernel.
            unsafe { accumulate_avx2_fma(at, chunks, out) };
            return;
        }
    }
    accumulate_portable(at, chunks, out);
}

/// [`accumulate_portable`] compiled for AVX2 + FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn accumulate_avx2_fma<const NCH: usize, const NCHD: usize>(
    at: [f64; 4],
    chunks: &[Chunk; NCH],
    out: &mut Sample<NCH, NCHD>,
) {
    accumulate_portable(at, chunks, out);
}

/// Σ_mn a_mn t_x^m t_y^n per field at `at` = [t_x, 1/h_x, t_y, 1/h_y] by Horner's rule, nested:
/// g_m = Σ_n a_mn t_y^n (and h_m = ∂g_m/∂t_y for the gradient chunks), then the same in t_x:
/// the value for every chunk, the gradient for the first `NCHD` (15 fused multiply-adds per
/// value; with the gradient 28 and 12 multiplications, each over a chunk's four fields side by
/// side, instead of 48 weights formed per call and 16 + 2 × 12 multiply-adds).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // the lane index runs over several arrays in lockstep
fn accumulate_portable<const NCH: usize, const NCHD: usize>(
    at: [f64; 4],
    chunks: &[Chunk; NCH],
    out: &mut Sample<NCH, NCHD>,
) {
    let [tx, inv_hx, ty, inv_hy] = at;
    for (c, ch) in chunks.iter().enumerate() {
        let mut g = [[0.0; LANES]; 4];
        for (m, gm) in g.iter_mut().enumerate() {
            for l in 0..LANES {
                let acc = ch[4 * m + 3][l].mul_add(ty, ch[4 * m + 2][l]);
                gm[l] = acc.mul_add(ty, ch[4 * m + 1][l]).mul_add(ty, ch[4 * m][l]);
            }
        }
        for l in 0..LANES {
            out.f[c][l] = g[3][l]
                .mul_add(tx, g[2][l])
                .mul_add(tx, g[1][l])
                .mul_add(tx, g[0][l]);
        }
        if c < NCHD {
            let mut h = [[0.0; LANES]; 4];
            for (m, hm) in h.iter_mut().enumerate() {
                for l in 0..LANES {
                    let acc = (3.0 * ch[4 * m + 3][l]).mul_add(ty, 2.0 * ch[4 * m + 2][l]);
                    hm[l] = acc.mul_add(ty, ch[4 * m + 1][l]);
                }
            }
            for l in 0..LANES {
                let dx = (3.0 * g[3][l])
                    .mul_add(tx, 2.0 * g[2][l])
                    .mul_add(tx, g[1][l]);
                out.fx[c][l] = dx * inv_hx;
                let dy = h[3][l]
                    .mul_add(tx, h[2][l])
                    .mul_add(tx, h[1][l])
                    .mul_add(tx, h[0][l]);
                out.fy[c][l] = dy * inv_hy;
            }
        }
    }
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
        let m = MultiGrid::<1, 1>::new(x, y, &[v, w]).unwrap();
        let mut n = 0;
        for a in [2.1, 2.13, 2.2, 2.3441, 2.5, 2.58] {
            for b in [4.0, 4.05, 4.33, 4.6, 4.99, 5.2, 5.55] {
                let r = g.eval(a, b);
                let mut s = Sample::<1, 1>::default();
                let ok = m.eval(a, b, &mut s) == Some(1);
                assert_eq!(r.is_some(), ok, "coverage at {a} {b}");
                if let (Some((f, fx, fy)), true) = (r, ok) {
                    n += 1;
                    assert!((f - s.f[0][0]).abs() < 1e-12 * f.abs().max(1.0));
                    assert!((fx - s.fx[0][0]).abs() < 1e-10 * fx.abs().max(1.0));
                    assert!((fy - s.fy[0][0]).abs() < 1e-10 * fy.abs().max(1.0));
                    assert!((2.0 * f + 1.0 - s.f[0][1]).abs() < 1e-11 * f.abs().max(1.0));
                }
            }
        }
        assert!(n > 20);
    }

    /// f = p(x) + q(y) + c x y with cubic p, q is reproduced exactly when its slopes are
    /// given (its cross-derivative c is then formed exactly too, the slopes being linear in
    /// the other variable), on a non-uniform grid, for several chunks of fields with
    /// value-only fields and two coverage groups; a NaN node removes only its own group's
    /// cells.
    #[test]
    fn reproduces_hermite_data_exactly_in_every_chunk_and_group() {
        let x = vec![2.0, 2.1, 2.25, 2.3, 2.5, 2.56];
        let y = vec![4.0, 4.2, 4.3, 4.7, 4.8];
        let poly = |k: usize, a: f64, b: f64| {
            let c = k as f64;
            (1.0 + c) * a * a * a - 0.5 * a * a + c * b * b * b - 2.0 * b + 0.3 * c * a * b
        };
        let grad = |k: usize, a: f64, b: f64| {
            let c = k as f64;
            (
                3.0 * (1.0 + c) * a * a - a + 0.3 * c * b,
                3.0 * c * b * b - 2.0 + 0.3 * c * a,
            )
        };
        let nodes = || {
            x.iter()
                .flat_map(|&a| y.iter().map(move |&b| (a, b)))
                .collect::<Vec<_>>()
        };
        let nf = 7;
        let mut vals: Vec<Vec<f64>> = (0..nf)
            .map(|k| nodes().iter().map(|&(a, b)| poly(k, a, b)).collect())
            .collect();
        let gx: Vec<Vec<f64>> = (0..nf)
            .map(|k| nodes().iter().map(|&(a, b)| grad(k, a, b).0).collect())
            .collect();
        let gy: Vec<Vec<f64>> = (0..nf)
            .map(|k| nodes().iter().map(|&(a, b)| grad(k, a, b).1).collect())
            .collect();
        // Field 6 (group 1) loses the node (x[5], y[4]).
        vals[6][5 * y.len() + 4] = f64::NAN;
        let spec: Vec<FieldSpec> = (0..nf)
            .map(|k| FieldSpec {
                values: &vals[k],
                slopes: Some((&gx[k], &gy[k])),
            })
            .collect();
        let group = [0, 0, 0, 0, 0, 1, 1];
        let m = MultiGrid::<2, 1>::with_slopes(x.clone(), y.clone(), &spec, &group).unwrap();
        let mut q = Sample::<2, 1>::default();
        let mut n = 0;
        for a in [2.0, 2.03, 2.17, 2.25, 2.41, 2.55, 2.56] {
            for b in [4.0, 4.11, 4.29, 4.5, 4.75, 4.8] {
                let mask = m.eval(a, b, &mut q).unwrap();
                let last_cell = a > 2.5 && b > 4.7;
                assert_eq!(mask, if last_cell { 1 } else { 3 }, "coverage at {a} {b}");
                for k in 0..nf {
                    if k >= 5 && last_cell {
                        continue;
                    }
                    let f = q.f[k / LANES][k % LANES];
                    assert!((f - poly(k, a, b)).abs() < 1e-12, "f{k} at {a} {b}");
                    if k < LANES {
                        let (gx, gy) = grad(k, a, b);
                        assert!((q.fx[0][k] - gx).abs() < 1e-11, "fx{k} at {a} {b}");
                        assert!((q.fy[0][k] - gy).abs() < 1e-11, "fy{k} at {a} {b}");
                    }
                    n += 1;
                }
            }
        }
        assert!(n > 250, "{n}");
        assert!(m.eval(1.99, 4.1, &mut q).is_none());
        assert!(m.eval(2.1, 4.81, &mut q).is_none());
    }
}
