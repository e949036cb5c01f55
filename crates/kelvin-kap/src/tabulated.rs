//! An opacity re-tabulated for one composition on a fine uniform grid, built lazily.
//!
//! [`crate::Cr16Opacity`] is a composite: the Freedman table on an irregular log T axis, OPAL
//! interpolated in X and Z, a blend of the two in log T, and continuations beyond both tables'
//! log R edges, each with its own cell search. For a planet's envelope, whose composition is
//! fixed, [`Tabulated`] samples the wrapped opacity once on a uniform grid in the tables' own
//! variables (log10 T, log10 R) and interpolates log10 κ there with the C¹ bicubic Hermite
//! scheme of [`kelvin_api::math::Grid2`], taking the wrapped opacity's own partials as node
//! slopes (the cross-derivative from the three-point formula). One call is then one uniform
//! cell lookup and one bicubic, as the pre-mixed EOS of `kelvin-eos` is for the EOS.
//!
//! The grid, 0.01 dex in log T and 0.1 dex in log R, contains every node line of the
//! embedded tables (Freedman's log T nodes are multiples of 0.01 dex, OPAL's of 0.05; their
//! log R nodes multiples of 0.2 and 0.5 dex), so the re-sampled surface follows the
//! wrapped one's cells rather than cutting across them. It is split into tiles of
//! [`TILE_CELLS`]² cells, each built on first use with a one-node halo (so node slopes at
//! tile edges are those of the whole grid) and then shared by every thread.
//!
//! Where the grid cannot answer — another composition, a point outside it, a cell with a
//! corner the wrapped opacity rejects — the wrapped opacity does, so its domain, errors and
//! messages are unchanged. `frac_lowt` is interpolated from its node values (three-point
//! slopes) and limited to [0, 1]. The accuracy against the direct evaluation is measured in
//! `tests/tabulated.rs` and recorded in docs/decisions.md.

use kelvin_api::math::Grid2;
use kelvin_api::{Composition, KapError, KapState, Opacity};
use std::f64::consts::LN_10;
use std::sync::{Arc, OnceLock};

/// Cells per tile side.
pub const TILE_CELLS: usize = 16;

/// Nodes per tile side: the tile's cells plus a one-node halo on each side.
const TILE_NODES: usize = TILE_CELLS + 3;

/// Lowest log10 T \[K\] of the grid (the Freedman table's first isotherm).
pub const LOG10_T_MIN: f64 = 1.88;
/// Node spacing in log10 T [dex].
pub const STEP_LOG10_T: f64 = 0.01;
/// Cells along log10 T: up to log10 T = 7.0.
const CELLS_T: usize = 512;
/// Lowest log10 R of the grid (both tables' first column).
pub const LOG10_R_MIN: f64 = -8.0;
/// Node spacing in log10 R [dex].
pub const STEP_LOG10_R: f64 = 0.1;
/// Cells along log10 R: up to log10 R = 12.
const CELLS_R: usize = 200;

/// Largest |Δ log10 κ| [dex] of a cell's interpolant at its centre against the wrapped
/// opacity for the cell to be served from the grid: half the 5e-4 dex rounding of the
/// tables' printed log10 κ (Freedman and OPAL print three decimals). Where the tables' own
/// cells are crossed by a kink of the combination (the cross-derivative of a bicubic Hermite
/// surface jumps across its cell edges, which one node value cannot follow), the re-sampled
/// surface differs by up to ~1e-3 dex; such cells, 1 % of the grid and 6 % of a sub-Neptune
/// track's calls, are deferred.
pub const CELL_CHECK_TOL_DEX: f64 = 2.5e-4;

/// Largest error of the partials ∂log10 κ/∂log10 R, ∂log10 κ/∂log10 T at a cell's centre,
/// relative to max(1, |partial|), for the cell to be served from the grid. The partials
/// enter only the Newton Jacobian, so they set how fast Newton converges, not where to.
pub const CELL_CHECK_TOL_PARTIAL: f64 = 1e-2;

/// Cells of tile column `tj` (along log R) that lie inside the grid.
fn reachable_columns(tj: usize) -> usize {
    CELLS_R.saturating_sub(tj * TILE_CELLS).min(TILE_CELLS)
}

/// log10 κ with its node slopes, and `frac_lowt`, on one tile.
#[derive(Debug)]
struct Tile {
    log10_kappa: Grid2,
    frac_lowt: Grid2,
    /// Per row of cells (log T), bit j set where cell j (log R) failed its centre check and
    /// is served by the wrapped opacity (e.g. where OPAL's log R continuation meets the
    /// Freedman table inside the blend, κ changes by dex within a cell).
    deferred: [u32; TILE_CELLS],
}

/// The wrapped opacity re-tabulated for one composition (see the module docs).
pub struct Tabulated {
    inner: Arc<dyn Opacity>,
    comp: Composition,
    tiles_r: usize,
    /// Per tile (ti · tiles_r + tj): `None` inside once built where no node could be sampled.
    tiles: Vec<OnceLock<Option<Box<Tile>>>>,
}

impl std::fmt::Debug for Tabulated {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tabulated")
            .field("inner", &self.inner.id())
            .field("comp", &self.comp)
            .field("tiles_built", &self.tiles_built())
            .finish()
    }
}

impl Tabulated {
    /// Re-tabulates `inner` for composition `comp` (no tile is built yet).
    pub fn new(inner: Arc<dyn Opacity>, comp: Composition) -> Self {
        let tiles_t = CELLS_T.div_ceil(TILE_CELLS);
        let tiles_r = CELLS_R.div_ceil(TILE_CELLS);
        Self {
            inner,
            comp,
            tiles_r,
            tiles: (0..tiles_t * tiles_r).map(|_| OnceLock::new()).collect(),
        }
    }

    /// The composition the grid is for (other compositions go to the wrapped opacity).
    pub fn composition(&self) -> Composition {
        self.comp
    }

    /// Number of tiles built so far.
    pub fn tiles_built(&self) -> usize {
        self.tiles.iter().filter(|t| t.get().is_some()).count()
    }

    /// Samples the wrapped opacity on tile (`ti`, `tj`) with its halo.
    fn build_tile(&self, ti: usize, tj: usize) -> Option<Box<Tile>> {
        let n = TILE_NODES;
        let node = |k: usize, tile: usize| (tile * TILE_CELLS + k) as f64 - 1.0;
        let v: Vec<f64> = (0..n)
            .map(|k| LOG10_T_MIN + node(k, ti) * STEP_LOG10_T)
            .collect();
        let u: Vec<f64> = (0..n)
            .map(|k| LOG10_R_MIN + node(k, tj) * STEP_LOG10_R)
            .collect();
        let mut f = vec![f64::NAN; n * n];
        let mut f_v = vec![f64::NAN; n * n];
        let mut f_u = vec![f64::NAN; n * n];
        let mut frac = vec![f64::NAN; n * n];
        let mut any = false;
        for (i, &log10_t) in v.iter().enumerate() {
            for (j, &log10_r) in u.iter().enumerate() {
                // ln ρ = (log10 R + 3 log10 T − 18) ln 10.
                let ln_rho = (log10_r + 3.0 * log10_t - 18.0) * LN_10;
                let Ok(k) = self.inner.kappa(&self.comp, ln_rho, log10_t * LN_10) else {
                    continue;
                };
                any = true;
                let at = i * n + j;
                f[at] = k.ln_kappa / LN_10;
                f_u[at] = k.d_ln_kappa_d_ln_rho;
                f_v[at] = k.d_ln_kappa_d_ln_t + 3.0 * k.d_ln_kappa_d_ln_rho;
                frac[at] = k.frac_lowt;
            }
        }
        if !any {
            return None;
        }
        // The axes are strictly increasing and the arrays match them, so neither build can
        // fail; if one did, the tile would defer to the wrapped opacity.
        let log10_kappa = Grid2::with_slopes(v.clone(), u.clone(), f, f_v, f_u).ok()?;
        let frac_lowt = Grid2::new(v.clone(), u.clone(), frac).ok()?;
        // Each cell's interpolant against the wrapped opacity at its centre.
        let mut deferred = [0u32; TILE_CELLS];
        // Cells of the last tile along log R beyond the grid (log R > 12) are never looked up.
        let cols = reachable_columns(tj);
        for (ci, row) in deferred.iter_mut().enumerate() {
            for cj in 0..cols {
                let (i, j) = (ci + 1, cj + 1);
                let (log10_t, log10_r) = (0.5 * (v[i] + v[i + 1]), 0.5 * (u[j] + u[j + 1]));
                let ln_rho = (log10_r + 3.0 * log10_t - 18.0) * LN_10;
                let direct = self.inner.kappa(&self.comp, ln_rho, log10_t * LN_10);
                let ok = match (direct, log10_kappa.eval_cell(i, j, 0.5, 0.5)) {
                    (Ok(k), Some((g, g_v, g_u))) => {
                        let k_u = k.d_ln_kappa_d_ln_rho;
                        let k_v = k.d_ln_kappa_d_ln_t + 3.0 * k_u;
                        let close = |a: f64, b: f64| {
                            (a - b).abs() <= CELL_CHECK_TOL_PARTIAL * a.abs().max(1.0)
                        };
                        (k.ln_kappa / LN_10 - g).abs() <= CELL_CHECK_TOL_DEX
                            && close(k_u, g_u)
                            && close(k_v, g_v)
                            // A cell whose frac_lowt cannot be interpolated (a NaN node:
                            // NaN everywhere in the cell) is deferred, so that `kappa` and
                            // `kappa_without_fraction` serve the same cells.
                            && frac_lowt.value_in_cell(i, j, 0.5, 0.5).is_some()
                    }
                    _ => false,
                };
                if !ok {
                    *row |= 1 << cj;
                }
            }
        }
        Some(Box::new(Tile {
            log10_kappa,
            frac_lowt,
            deferred,
        }))
    }

    /// Cells of the tiles built so far: (served from the grid, deferred to the wrapped
    /// opacity by their centre check).
    pub fn cells_built(&self) -> (usize, usize) {
        let mut deferred = 0;
        let mut built = 0;
        for (k, t) in self.tiles.iter().enumerate() {
            let Some(Some(t)) = t.get() else { continue };
            let cols = reachable_columns(k % self.tiles_r);
            built += TILE_CELLS * cols;
            deferred += t
                .deferred
                .iter()
                .map(|r| r.count_ones() as usize)
                .sum::<usize>();
        }
        (built - deferred, deferred)
    }

    /// The interpolated state, or `None` where the grid does not answer; `frac_lowt` is
    /// interpolated only `with_fraction` (NaN otherwise).
    #[inline(always)]
    fn lookup(&self, ln_rho: f64, ln_t: f64, with_fraction: bool) -> Option<KapState> {
        let log10_t = ln_t / LN_10;
        let log10_r = ln_rho / LN_10 - 3.0 * log10_t + 18.0;
        let gv = (log10_t - LOG10_T_MIN) / STEP_LOG10_T;
        let gu = (log10_r - LOG10_R_MIN) / STEP_LOG10_R;
        if !(gv >= 0.0 && gu >= 0.0) {
            return None;
        }
        // Through u32 (cheaper than the saturating f64 → usize): beyond u32::MAX it saturates,
        // far outside the grid either way.
        let (ci, cj) = (gv as u32 as usize, gu as u32 as usize);
        if ci >= CELLS_T || cj >= CELLS_R {
            return None;
        }
        let (ti, tj) = (ci / TILE_CELLS, cj / TILE_CELLS);
        let tile = self
            .tiles
            .get(ti * self.tiles_r + tj)?
            .get_or_init(|| self.build_tile(ti, tj))
            .as_deref()?;
        // The cell in the tile's grid (one halo node before its first), at the coordinates
        // in the whole grid's cell (the tile's axes are the same nodes, equal to rounding).
        let (i, j) = (ci % TILE_CELLS + 1, cj % TILE_CELLS + 1);
        if tile.deferred[i - 1] & (1 << (j - 1)) != 0 {
            return None;
        }
        let (tx, ty) = (gv - ci as f64, gu - cj as f64);
        let (f, f_v, f_u) = tile.log10_kappa.eval_cell(i, j, tx, ty)?;
        let frac = if with_fraction {
            tile.frac_lowt.value_in_cell(i, j, tx, ty)?
        } else {
            f64::NAN
        };
        Some(KapState {
            ln_kappa: f * LN_10,
            d_ln_kappa_d_ln_rho: f_u,
            d_ln_kappa_d_ln_t: f_v - 3.0 * f_u,
            // The cubic may overshoot the [0, 1] of its nodes by a little between them.
            frac_lowt: frac.clamp(0.0, 1.0),
        })
    }
}

impl Opacity for Tabulated {
    /// The wrapped opacity's id: the grid is a faster evaluation of the same opacity.
    fn id(&self) -> &'static str {
        self.inner.id()
    }

    fn kappa(&self, comp: &Composition, ln_rho: f64, ln_t: f64) -> Result<KapState, KapError> {
        if *comp == self.comp {
            if let Some(k) = self.lookup(ln_rho, ln_t, true) {
                return Ok(k);
            }
        }
        self.inner.kappa(comp, ln_rho, ln_t)
    }

    /// Without the interpolation of `frac_lowt` (≈ 10 % of a lookup).
    fn kappa_without_fraction(
        &self,
        comp: &Composition,
        ln_rho: f64,
        ln_t: f64,
    ) -> Result<KapState, KapError> {
        if *comp == self.comp {
            if let Some(k) = self.lookup(ln_rho, ln_t, false) {
                return Ok(k);
            }
        }
        self.inner.kappa(comp, ln_rho, ln_t)
    }
}
