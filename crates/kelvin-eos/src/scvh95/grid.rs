//! A fused multi-field bicubic Hermite interpolant.
//!
//! Same scheme as [`kelvin_api::math::Grid2`] (three-point node slopes, one-sided at edges and
//! next to missing entries, cross-derivatives from the same formula, tensor-product cubic
//! Hermite: C¹), but all fields of one table (or of several tables on one grid) share a single
//! cell lookup and one set of weights. One SCvH evaluation needs 13 fields per species.
//!
//! For speed the Hermite data are converted to the power form of the bicubic on each cell
//! (16 coefficients per field and cell, stored fields-innermost in chunks of four), so an
//! evaluation is a sweep of fused multiply-adds over one contiguous block, run with AVX2 + FMA
//! where the CPU has them. This stores each node's data in the four cells around it (≈ 13 MB
//! for the whole SCvH tables instead of ≈ 5 MB of node data), so a lazy grid forms them per
//! tile of cells on the tile's first use ([`BuildOptions`]); its node data may also be laid out
//! ahead of time and read in place ([`MultiGrid::to_bytes`], [`MultiGrid::from_bytes`]). The
//! equality with `Grid2` (and the exact reproduction of Hermite data, tiles formed on first use
//! or at build time) is checked in unit tests below. Node slopes come from
//! [`kelvin_api::math::node_slopes`].

use kelvin_api::math::{
    bicubic_power_coefficients, cross_derivative_from_slopes, hermite_node, slopes_along_x,
    slopes_along_y, Axis, InterpError,
};
use std::sync::OnceLock;

/// Node slopes of every field along x (`dir = 0`) or y (`dir = 1`); `vals[i * ny + j]`.
pub(crate) fn slopes_2d(x: &[f64], y: &[f64], vals: &[f64], dir: usize) -> Vec<f64> {
    if dir == 0 {
        slopes_along_x(x, y.len(), vals)
    } else {
        slopes_along_y(y, vals)
    }
}

/// One field to build: values and, optionally, tabulated node slopes (∂/∂x, ∂/∂y).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FieldSpec<'a> {
    /// Values, `[i * ny + j]`.
    pub values: &'a [f64],
    /// Node slopes along x and y, same layout.
    pub slopes: Option<(&'a [f64], &'a [f64])>,
}

impl<'a> FieldSpec<'a> {
    /// Specs of fields given by their values alone (node slopes by the three-point formula).
    #[cfg(test)]
    pub(crate) fn values_only(fields: &'a [Vec<f64>]) -> Vec<Self> {
        fields
            .iter()
            .map(|f| FieldSpec {
                values: f,
                slopes: None,
            })
            .collect()
    }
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
/// formed from the Hermite node data (values, slopes, cross-derivatives) at build time or,
/// for a lazy grid, with the rest of its tile on the tile's first use, and laid out
/// fields-innermost, so an evaluation is 16 (value) + 2 × 12 (gradient) fused multiply-adds
/// per field over one contiguous block. The interpolant is exactly the
/// Hermite one of [`kelvin_api::math::Grid2`] (same node slopes), up to rounding.
#[derive(Debug, Clone)]
pub(crate) struct MultiGrid<const NCH: usize, const NCHD: usize> {
    ax: Axis,
    ay: Axis,
    /// Per cell (i·(ny−1) + j): bit g set when all four corners of every field of group g
    /// are present (and the cell lies in the build window).
    cell_ok: Vec<u8>,
    /// Per cell: index of its first chunk in its tile's block (meaningful where `cell_ok` ≠ 0).
    cell_block: Vec<u32>,
    /// Cells are grouped in square tiles of 2^`tile_shift` cells a side; tile
    /// (i >> tile_shift, j >> tile_shift) is `tiles[ti · tiles_y + tj]`.
    tile_shift: u32,
    tiles_y: usize,
    /// Per tile: the chunks of its covered cells, `NCH` consecutive ones per cell, formed on
    /// the tile's first use (lazy grids) or at build time.
    tiles: Vec<OnceLock<Box<[Chunk]>>>,
    /// A grid formed at build time: its one tile's chunks, held here so that an evaluation
    /// reaches them through one pointer (empty for a lazy grid).
    eager: Box<[Chunk]>,
    /// Hermite node data `[f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y]` per field and node (n = i·ny + j),
    /// kept by a lazy grid (its tiles are formed from them); none for a grid formed at build
    /// time.
    nodes: NodeData,
}

/// The Hermite node data of a [`MultiGrid`].
#[derive(Debug, Clone)]
enum NodeData {
    /// None kept (every tile formed).
    Dropped,
    /// Formed at build time: `[field][node]`.
    Owned(Vec<Vec<[f64; 4]>>),
    /// Laid out ahead of time ([`MultiGrid::to_bytes`]) and read in place: little-endian
    /// f64, field-major, four per node; only the pages of the tiles formed are read.
    Embedded {
        bytes: &'static [u8],
        fields: usize,
        nodes: usize,
    },
}

impl NodeData {
    fn fields(&self) -> usize {
        match self {
            Self::Dropped => 0,
            Self::Owned(v) => v.len(),
            Self::Embedded { fields, .. } => *fields,
        }
    }

    /// `[f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y]` of `field` at node `n` (NaN if not kept).
    #[inline]
    fn get(&self, field: usize, n: usize) -> [f64; 4] {
        match self {
            Self::Dropped => [f64::NAN; 4],
            Self::Owned(v) => v[field][n],
            Self::Embedded { bytes, nodes, .. } => {
                let at = 32 * (field * nodes + n);
                let mut d = [f64::NAN; 4];
                if let Some(raw) = bytes.get(at..at + 32) {
                    for (v, b) in d.iter_mut().zip(raw.chunks_exact(8)) {
                        let mut le = [0u8; 8];
                        le.copy_from_slice(b);
                        *v = f64::from_le_bytes(le);
                    }
                }
                d
            }
        }
    }
}

/// Leading bytes of [`MultiGrid::to_bytes`]' layout, with its version.
const BYTES_MAGIC: &[u8; 8] = b"KLVMGRD1";

/// How [`MultiGrid::build`] forms the power-form coefficients.
#[derive(Debug, Clone)]
pub(crate) struct BuildOptions {
    /// Only cells (i, j) with i in `.0` and j in `.1` are formed; the others are left
    /// uncovered (e.g. the halo cells of a tile whose nodes are there only for slopes).
    pub window: Option<(std::ops::Range<usize>, std::ops::Range<usize>)>,
    /// `Some(k)`: coefficients are formed per tile of 2^k × 2^k cells on its first use
    /// (the node data are kept until then); `None`: all at build time.
    pub lazy_tile_shift: Option<u32>,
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
        let spec = FieldSpec::values_only(fields);
        Self::with_slopes(x, y, &spec, &vec![0; fields.len()])
    }

    /// [`Self::build`] with every cell formed at build time.
    #[cfg(test)]
    pub(crate) fn with_slopes(
        x: Vec<f64>,
        y: Vec<f64>,
        fields: &[FieldSpec<'_>],
        group: &[u8],
    ) -> Result<Self, InterpError> {
        Self::build(
            x,
            y,
            fields,
            group,
            &BuildOptions {
                window: None,
                lazy_tile_shift: None,
            },
        )
    }

    /// Builds from field values and, where known, their node slopes (∂/∂x, ∂/∂y): a field
    /// with tabulated derivatives is then interpolated in the Hermite sense with those
    /// derivatives; its cross-derivative is the average of ∂/∂y of the x-slopes and ∂/∂x of
    /// the y-slopes by the three-point formula. `group[k]` (< 8) is the coverage group of
    /// field k. Fewer than `4·NCH` fields may be given: the rest are zero padding. `options`
    /// say which cells are formed and when ([`BuildOptions`]); the interpolant on a formed
    /// cell does not depend on them.
    pub(crate) fn build(
        x: Vec<f64>,
        y: Vec<f64>,
        fields: &[FieldSpec<'_>],
        group: &[u8],
        options: &BuildOptions,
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
        // Hermite node data per field: [f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y] at node n.
        let mut nodes = Vec::with_capacity(nf);
        // Per node: bit g set when some field of group g lacks a finite datum there.
        let mut node_bad = vec![0u8; nx * ny];
        for (spec, &g) in fields.iter().zip(group) {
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
            let node: Vec<[f64; 4]> = (0..nx * ny)
                .map(|n| hermite_node(vals[n], fx[n], fy[n], fxy[n]))
                .collect();
            for (bad, d) in node_bad.iter_mut().zip(&node) {
                if d.iter().any(|v| !v.is_finite()) {
                    *bad |= 1 << g;
                }
            }
            nodes.push(node);
        }
        let used = group.iter().fold(0u8, |m, &g| m | (1 << g));
        let (cells_x, cells_y) = (nx - 1, ny - 1);
        let (wi, wj) = options.window.clone().unwrap_or((0..cells_x, 0..cells_y));
        // A grid formed at build time is one tile.
        let tile_shift = options.lazy_tile_shift.unwrap_or(usize::BITS - 1);
        if options
            .lazy_tile_shift
            .is_some_and(|k| k >= usize::BITS - 1)
        {
            return Err(InterpError::Shape {
                expected: (usize::BITS - 2) as usize,
                got: tile_shift as usize,
            });
        }
        let mut cell_ok = vec![0u8; cells_x * cells_y];
        for i in 0..cells_x {
            for j in 0..cells_y {
                if !(wi.contains(&i) && wj.contains(&j)) {
                    continue;
                }
                let bad = node_bad[i * ny + j]
                    | node_bad[i * ny + j + 1]
                    | node_bad[(i + 1) * ny + j]
                    | node_bad[(i + 1) * ny + j + 1];
                cell_ok[i * cells_y + j] = used & !bad;
            }
        }
        let mut grid = Self::from_parts(ax, ay, cell_ok, tile_shift, NodeData::Owned(nodes))?;
        if options.lazy_tile_shift.is_none() {
            // One tile (the shift exceeds any cell index).
            grid.eager = grid.form_tile(0);
            grid.tiles = Vec::new();
            grid.nodes = NodeData::Dropped;
        }
        Ok(grid)
    }

    /// The grid with its cells' coverage, tiles not yet formed: each covered cell's place
    /// in its tile's block (cells in row-major order within a tile).
    fn from_parts(
        ax: Axis,
        ay: Axis,
        cell_ok: Vec<u8>,
        tile_shift: u32,
        nodes: NodeData,
    ) -> Result<Self, InterpError> {
        let (cells_x, cells_y) = (ax.len() - 1, ay.len() - 1);
        if cell_ok.len() != cells_x * cells_y {
            return Err(InterpError::Shape {
                expected: cells_x * cells_y,
                got: cell_ok.len(),
            });
        }
        let tiles_x = (cells_x.saturating_sub(1) >> tile_shift) + 1;
        let tiles_y = (cells_y.saturating_sub(1) >> tile_shift) + 1;
        let mut cell_block = vec![u32::MAX; cells_x * cells_y];
        let mut tile_chunks = vec![0usize; tiles_x * tiles_y];
        for i in 0..cells_x {
            for j in 0..cells_y {
                let cell = i * cells_y + j;
                if cell_ok[cell] == 0 {
                    continue;
                }
                let t = (i >> tile_shift) * tiles_y + (j >> tile_shift);
                cell_block[cell] =
                    u32::try_from(tile_chunks[t]).map_err(|_| InterpError::Shape {
                        expected: u32::MAX as usize,
                        got: tile_chunks[t],
                    })?;
                tile_chunks[t] += NCH;
            }
        }
        Ok(Self {
            ax,
            ay,
            cell_ok,
            cell_block,
            tile_shift,
            tiles_y,
            tiles: (0..tiles_x * tiles_y).map(|_| OnceLock::new()).collect(),
            eager: Box::new([]),
            nodes,
        })
    }

    /// The grid laid out as bytes, to be embedded and read back by [`Self::from_bytes`]
    /// (a lazy grid only: one formed at build time keeps no node data). Layout, all
    /// little-endian: the magic `KLVMGRD1`; u64 nx, ny, number of fields, `NCH`, tile
    /// shift; the x and y axes (f64); the cells' coverage masks (u8, (nx−1)(ny−1), padded
    /// with zeros to a multiple of 8); the node data (f64, per field, per node
    /// f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y).
    pub(crate) fn to_bytes(&self) -> Option<Vec<u8>> {
        let NodeData::Owned(nodes) = &self.nodes else {
            return None;
        };
        let mut out = Vec::new();
        out.extend_from_slice(BYTES_MAGIC);
        for v in [
            self.ax.len(),
            self.ay.len(),
            nodes.len(),
            NCH,
            self.tile_shift as usize,
        ] {
            out.extend_from_slice(&(v as u64).to_le_bytes());
        }
        for &p in self.ax.points().iter().chain(self.ay.points()) {
            out.extend_from_slice(&p.to_le_bytes());
        }
        out.extend_from_slice(&self.cell_ok);
        out.resize(out.len().next_multiple_of(8), 0);
        for field in nodes {
            for d in field {
                for v in d {
                    out.extend_from_slice(&v.to_le_bytes());
                }
            }
        }
        Some(out)
    }

    /// The grid of [`Self::to_bytes`], its node data read in place from `bytes` as tiles
    /// are formed. Errors if the layout does not match (another version, other sizes).
    pub(crate) fn from_bytes(bytes: &'static [u8]) -> Result<Self, InterpError> {
        let short = |need: usize| InterpError::Shape {
            expected: need,
            got: bytes.len(),
        };
        if bytes.get(..8) != Some(&BYTES_MAGIC[..]) {
            return Err(short(8));
        }
        let word = |k: usize| -> Result<usize, InterpError> {
            let at = 8 + 8 * k;
            let raw = bytes.get(at..at + 8).ok_or(short(at + 8))?;
            let mut le = [0u8; 8];
            le.copy_from_slice(raw);
            usize::try_from(u64::from_le_bytes(le)).map_err(|_| short(at + 8))
        };
        let (nx, ny, nf, nch, shift) = (word(0)?, word(1)?, word(2)?, word(3)?, word(4)?);
        let mismatch = |expected: usize, got: usize| InterpError::Shape { expected, got };
        if nch != NCH {
            return Err(mismatch(NCH, nch));
        }
        if nf > Self::K {
            return Err(mismatch(Self::K, nf));
        }
        if nx < 2 || ny < 2 {
            return Err(mismatch(2, nx.min(ny)));
        }
        if shift >= (usize::BITS - 1) as usize {
            return Err(mismatch((usize::BITS - 2) as usize, shift));
        }
        // The whole layout's size, checked before any of it is read.
        let axes_at = 8 + 8 * 5;
        let sizes = (|| {
            let cells_at = axes_at + 8 * nx.checked_add(ny)?;
            let cells = (nx - 1).checked_mul(ny - 1)?;
            let nodes_at = cells_at.checked_add(cells)?.next_multiple_of(8);
            let need =
                nodes_at.checked_add(nf.checked_mul(nx)?.checked_mul(ny)?.checked_mul(32)?)?;
            Some((cells_at, cells, nodes_at, need))
        })();
        let Some((cells_at, cells, nodes_at, need)) = sizes else {
            return Err(short(usize::MAX));
        };
        if bytes.len() != need {
            return Err(short(need));
        }
        let f64_at = |at: usize| -> Result<f64, InterpError> {
            let raw = bytes.get(at..at + 8).ok_or(short(at + 8))?;
            let mut le = [0u8; 8];
            le.copy_from_slice(raw);
            Ok(f64::from_le_bytes(le))
        };
        let x = (0..nx)
            .map(|k| f64_at(axes_at + 8 * k))
            .collect::<Result<Vec<_>, _>>()?;
        let y = (0..ny)
            .map(|k| f64_at(axes_at + 8 * (nx + k)))
            .collect::<Result<Vec<_>, _>>()?;
        let cell_ok = bytes
            .get(cells_at..cells_at + cells)
            .ok_or(short(cells_at + cells))?
            .to_vec();
        Self::from_parts(
            Axis::new(x)?,
            Axis::new(y)?,
            cell_ok,
            shift as u32,
            NodeData::Embedded {
                bytes: &bytes[nodes_at..],
                fields: nf,
                nodes: nx * ny,
            },
        )
    }

    /// Number of fields whose node data are kept (0 for a grid formed at build time).
    pub(crate) fn fields(&self) -> usize {
        self.nodes.fields()
    }

    /// The power-form coefficients of the covered cells of tile `t`, in the order of
    /// `cell_block`.
    fn form_tile(&self, t: usize) -> Box<[Chunk]> {
        let (ti, tj) = (t / self.tiles_y, t % self.tiles_y);
        let (nx, ny) = (self.ax.len(), self.ay.len());
        let side = 1usize << self.tile_shift.min(usize::BITS - 2);
        let rows = (ti * side)..((ti + 1).saturating_mul(side)).min(nx - 1);
        let cols = (tj * side)..((tj + 1).saturating_mul(side)).min(ny - 1);
        let xs = self.ax.points();
        let ys = self.ay.points();
        // Sized at once: growing it cell by cell would copy and page in up to twice as much.
        let covered = rows
            .clone()
            .map(|i| {
                let row = &self.cell_ok[i * (ny - 1)..(i + 1) * (ny - 1)];
                row[cols.clone()].iter().filter(|&&ok| ok != 0).count()
            })
            .sum::<usize>();
        let mut coef = Vec::with_capacity(covered * NCH);
        for i in rows {
            for j in cols.clone() {
                let cell = i * (ny - 1) + j;
                if self.cell_ok[cell] == 0 {
                    continue;
                }
                let corners = [
                    i * ny + j,
                    i * ny + j + 1,
                    (i + 1) * ny + j,
                    (i + 1) * ny + j + 1,
                ];
                let (hx, hy) = (xs[i + 1] - xs[i], ys[j + 1] - ys[j]);
                let base = coef.len();
                debug_assert_eq!(base, self.cell_block[cell] as usize);
                coef.resize(base + NCH, [[0.0; LANES]; 16]);
                let block = &mut coef[base..];
                for fi in 0..self.nodes.fields() {
                    let a =
                        bicubic_power_coefficients(&corners.map(|n| self.nodes.get(fi, n)), hx, hy);
                    for (k, &v) in a.iter().enumerate() {
                        block[fi / LANES][k][fi % LANES] = v;
                    }
                }
            }
        }
        coef.into_boxed_slice()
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
        let coef: &[Chunk] = if self.eager.is_empty() {
            let t = (i >> self.tile_shift) * self.tiles_y + (j >> self.tile_shift);
            self.tiles.get(t)?.get_or_init(|| self.form_tile(t))
        } else {
            &self.eager
        };
        let b = *self.cell_block.get(cell)? as usize;
        let chunks: &[Chunk; NCH] = coef.get(b..b + NCH)?.try_into().ok()?;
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

    /// Tiles formed on first use give the interpolant formed at build time bit for bit, in
    /// every cell and at the tile seams; a build window leaves the cells outside it uncovered
    /// and the cells inside unchanged.
    #[test]
    fn lazy_tiles_and_windows_do_not_change_the_interpolant() {
        let x: Vec<f64> = (0..11)
            .map(|i| 1.0 + 0.1 * i as f64 + 0.003 * (i * i) as f64)
            .collect();
        let y: Vec<f64> = (0..9).map(|j| -2.0 + 0.25 * j as f64).collect();
        let fields: Vec<Vec<f64>> = (0..5)
            .map(|k| {
                x.iter()
                    .flat_map(|&a| {
                        y.iter().map(move |&b| {
                            // A ragged NaN corner in field 3.
                            if k == 3 && a > 1.8 && b > 0.0 {
                                f64::NAN
                            } else {
                                (a * (k as f64 + 1.0)).sin() * b.exp() + a * b
                            }
                        })
                    })
                    .collect()
            })
            .collect();
        let spec = FieldSpec::values_only(&fields);
        let group = [0, 0, 0, 1, 0];
        let eager = MultiGrid::<2, 1>::with_slopes(x.clone(), y.clone(), &spec, &group).unwrap();
        let options = |window, lazy_tile_shift| BuildOptions {
            window,
            lazy_tile_shift,
        };
        let lazy =
            MultiGrid::<2, 1>::build(x.clone(), y.clone(), &spec, &group, &options(None, Some(1)))
                .unwrap();
        let window = Some((2..7, 1..5));
        let windowed =
            MultiGrid::<2, 1>::build(x.clone(), y.clone(), &spec, &group, &options(window, None))
                .unwrap();
        let (mut p, mut q, mut r) = (Sample::default(), Sample::default(), Sample::default());
        let mut inside = 0;
        for a in (0..=60).map(|k| x[0] + (x[10] - x[0]) * k as f64 / 60.0) {
            for b in (0..=40).map(|k| y[0] + (y[8] - y[0]) * k as f64 / 40.0) {
                let m_eager = eager.eval(a, b, &mut p);
                assert_eq!(lazy.eval(a, b, &mut q), m_eager, "coverage at {a} {b}");
                assert_eq!(format!("{p:?}"), format!("{q:?}"), "at {a} {b}");
                let (i, _) = eager.ax.locate(a).unwrap();
                let (j, _) = eager.ay.locate(b).unwrap();
                let m_window = windowed.eval(a, b, &mut r);
                if (2..7).contains(&i) && (1..5).contains(&j) {
                    inside += 1;
                    assert_eq!(m_window, m_eager);
                    assert_eq!(format!("{p:?}"), format!("{r:?}"), "at {a} {b}");
                } else {
                    assert_eq!(m_window, Some(0), "outside the window at {a} {b}");
                }
            }
        }
        assert!(inside > 300, "{inside}");
        assert!(lazy.tiles.len() > 1 && eager.tiles.is_empty() && !eager.eager.is_empty());
    }

    /// A lazy grid laid out as bytes and read back in place evaluates bit for bit as the grid
    /// it came from; a truncated or corrupted layout is an error, never a panic.
    #[test]
    fn a_grid_read_back_from_its_bytes_is_the_same_and_bad_bytes_are_errors() {
        let x: Vec<f64> = (0..9)
            .map(|i| 0.5 + 0.2 * i as f64 + 0.01 * (i * i) as f64)
            .collect();
        let y: Vec<f64> = (0..12).map(|j| -1.0 + 0.3 * j as f64).collect();
        let fields: Vec<Vec<f64>> = (0..6)
            .map(|k| {
                x.iter()
                    .flat_map(|&a| {
                        y.iter().map(move |&b| {
                            if k == 4 && a + b > 3.5 {
                                f64::NAN
                            } else {
                                (a * (k as f64 + 0.5)).cos() * (0.3 * b).exp() - a * b
                            }
                        })
                    })
                    .collect()
            })
            .collect();
        let spec = FieldSpec::values_only(&fields);
        let group = [0, 0, 0, 0, 1, 0];
        let options = BuildOptions {
            window: None,
            lazy_tile_shift: Some(2),
        };
        let built =
            MultiGrid::<2, 1>::build(x.clone(), y.clone(), &spec, &group, &options).unwrap();
        let bytes: &'static [u8] = Box::leak(built.to_bytes().unwrap().into_boxed_slice());
        let read = MultiGrid::<2, 1>::from_bytes(bytes).unwrap();
        let (mut p, mut q) = (Sample::default(), Sample::default());
        for a in (0..=50).map(|k| x[0] + (x[8] - x[0]) * k as f64 / 50.0) {
            for b in (0..=50).map(|k| y[0] + (y[11] - y[0]) * k as f64 / 50.0) {
                assert_eq!(built.eval(a, b, &mut p), read.eval(a, b, &mut q));
                assert_eq!(format!("{p:?}"), format!("{q:?}"), "at {a} {b}");
            }
        }
        // A grid formed at build time keeps no node data to lay out.
        let eager = MultiGrid::<2, 1>::with_slopes(x, y, &spec, &group).unwrap();
        assert!(eager.to_bytes().is_none());
        // Every truncation, and a corrupted word of the header, is an error.
        for len in (0..bytes.len()).step_by(97).chain([bytes.len() - 1]) {
            assert!(
                MultiGrid::<2, 1>::from_bytes(&bytes[..len]).is_err(),
                "{len}"
            );
        }
        for word in 0..5 {
            for bad in [0u64, 1, 3, 64, u64::MAX / 2, u64::MAX] {
                let mut b = bytes.to_vec();
                b[8 + 8 * word..16 + 8 * word].copy_from_slice(&bad.to_le_bytes());
                let b: &'static [u8] = Box::leak(b.into_boxed_slice());
                let r = MultiGrid::<2, 1>::from_bytes(b);
                // Word 4 (the tile shift) may take other valid values; the layout then still
                // reads, with other tiles.
                if word != 4 || bad >= 63 {
                    assert!(r.is_err(), "word {word} = {bad}");
                }
            }
        }
        let mut b = bytes.to_vec();
        b[0] ^= 1;
        assert!(MultiGrid::<2, 1>::from_bytes(Box::leak(b.into_boxed_slice())).is_err());
    }
}
