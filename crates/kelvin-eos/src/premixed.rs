//! A pre-mixed EOS table for one composition, built lazily from any [`Eos`].
//!
//! MESA does not mix its H and He tables at every call: its eosDT tables are pre-mixed per
//! (X, Z) and interpolated once. [`Premixed`] does the same for an envelope of fixed
//! composition. It samples the wrapped EOS on a uniform (ln T, ln P) grid and interpolates
//! the mixture with the C¹ bicubic Hermite scheme of the SCvH tables, so one evaluation is one
//! interpolation instead of two species interpolations, the ideal-gas blend and the
//! additive-volume mixing (the exp/log of the mixing entropy). Most of a track's EOS time goes
//! into that mixing.
//!
//! What is interpolated:
//! - ln ρ, s, u and ∇_ad, each with the wrapped EOS's (ln P, ln T) partials as the Hermite node
//!   slopes; the cross-derivative comes from the three-point formula on those slopes. The
//!   partials returned are the exact derivatives of the returned values, as the Newton
//!   Jacobian needs.
//! - c_p, μ and `frac_table` (values only, three-point slopes).
//! - χ_ρ, χ_T, c_v and Γ₁ are formed from the interpolated ln ρ partials, c_p and ∇_ad with
//!   the relations of [`crate::scvh95`] (χ_ρ = 1/(∂ln ρ/∂ln P)_T,
//!   χ_T = −(∂ln ρ/∂ln T)_P χ_ρ, c_v = c_p − P χ_T² (∂ln ρ/∂ln P)_T / (ρ T),
//!   Γ₁ = χ_ρ/(1 − χ_T ∇_ad)).
//!
//! The grid is split into tiles of [`TILE_CELLS`]² cells, each built on its first use (with a
//! one-node halo, so node slopes at tile edges are those of the whole grid) and then shared
//! by every thread. A track touches only the tiles along its adiabats.
//!
//! Where the table cannot answer, the wrapped EOS does, so the domain, its errors and its
//! messages are the wrapped EOS's own: another composition, a point outside the grid, a cell
//! with a corner the wrapped EOS rejects (the domain edges), and an interpolated state that
//! fails the physical checks (c_p > c_v > 0, 0 < ∇_ad < 1, χ_ρ > 0).
//!
//! Accuracy: against the wrapped SCvH95 EOS at the default steps, see the tests in
//! `tests/premixed.rs` and docs/decisions.md.

use crate::scvh95::grid::{BuildOptions, FieldSpec, MultiGrid, Sample};
use kelvin_api::{Composition, Dpt, Eos, EosError, EosState};
use std::f64::consts::LN_10;
use std::sync::{Arc, OnceLock};

/// Cells per tile side.
pub const TILE_CELLS: usize = 8;

/// Nodes per tile side: the tile's cells plus a one-node halo on each side.
const TILE_NODES: usize = TILE_CELLS + 3;

/// Grid of a [`Premixed`] table, in log10 (cgs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PremixedGrid {
    /// Lowest log10 T [K] of the grid.
    pub log10_t_min: f64,
    /// Highest log10 T [K].
    pub log10_t_max: f64,
    /// Lowest log10 P [dyn cm⁻²].
    pub log10_p_min: f64,
    /// Highest log10 P [dyn cm⁻²].
    pub log10_p_max: f64,
    /// Node spacing in log10 T [dex].
    pub step_log10_t: f64,
    /// Node spacing in log10 P [dex].
    pub step_log10_p: f64,
}

impl Default for PremixedGrid {
    /// The SCvH95 domain with its ideal-gas extensions (log T 1.5–7.06, log P −2–19) at
    /// 0.02 dex in T and 0.05 dex in P: a quarter of the SCvH isotherm spacing (0.08 dex) and
    /// of its pressure spacing (0.2 dex).
    fn default() -> Self {
        Self {
            log10_t_min: 1.5,
            log10_t_max: 7.06,
            log10_p_min: -2.0,
            log10_p_max: 19.0,
            step_log10_t: 0.02,
            step_log10_p: 0.05,
        }
    }
}

/// An invalid [`PremixedGrid`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("pre-mixed EOS grid: {0}")]
pub struct PremixedGridError(String);

/// Fields of a tile: 4 with gradients (chunk 0), 3 values only (chunk 1).
type TileGrid = MultiGrid<2, 1>;

/// One tile's interpolant, or `None` when the wrapped EOS rejected every node.
type Tile = Option<Box<TileGrid>>;

/// The wrapped EOS, pre-mixed for one composition; see the module docs.
pub struct Premixed {
    inner: Arc<dyn Eos>,
    comp: Composition,
    grid: PremixedGrid,
    ln_t0: f64,
    ln_p0: f64,
    h_ln_t: f64,
    h_ln_p: f64,
    cells_t: usize,
    cells_p: usize,
    tiles_p: usize,
    tiles: Vec<OnceLock<Tile>>,
}

impl std::fmt::Debug for Premixed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Premixed")
            .field("inner", &self.inner.id())
            .field("comp", &self.comp)
            .field("grid", &self.grid)
            .field("tiles_built", &self.tiles_built())
            .finish()
    }
}

impl Premixed {
    /// Wraps `inner` for `comp` on the default grid.
    pub fn new(inner: Arc<dyn Eos>, comp: Composition) -> Self {
        Self::build(inner, comp, PremixedGrid::default())
    }

    /// Wraps `inner` for `comp` on `grid`; an error for a non-finite, empty or inverted range
    /// or a step that is not positive.
    pub fn with_grid(
        inner: Arc<dyn Eos>,
        comp: Composition,
        grid: PremixedGrid,
    ) -> Result<Self, PremixedGridError> {
        let g = grid;
        let vals = [
            g.log10_t_min,
            g.log10_t_max,
            g.log10_p_min,
            g.log10_p_max,
            g.step_log10_t,
            g.step_log10_p,
        ];
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(PremixedGridError(format!(
                "non-finite bound or step in {g:?}"
            )));
        }
        if !(g.step_log10_t > 0.0 && g.step_log10_p > 0.0) {
            return Err(PremixedGridError(format!(
                "steps must be positive (log T {}, log P {})",
                g.step_log10_t, g.step_log10_p
            )));
        }
        if !(g.log10_t_max > g.log10_t_min && g.log10_p_max > g.log10_p_min) {
            return Err(PremixedGridError(format!(
                "empty range: log T [{}, {}], log P [{}, {}]",
                g.log10_t_min, g.log10_t_max, g.log10_p_min, g.log10_p_max
            )));
        }
        let (cells_t, cells_p) = Self::cells(&g);
        if cells_t.saturating_mul(cells_p) > 100_000_000 {
            return Err(PremixedGridError(format!(
                "{cells_t} × {cells_p} cells is too fine"
            )));
        }
        Ok(Self::build(inner, comp, grid))
    }

    /// Cells along ln T and ln P.
    fn cells(g: &PremixedGrid) -> (usize, usize) {
        let cells = |lo: f64, hi: f64, h: f64| ((hi - lo) / h).ceil() as usize;
        (
            cells(g.log10_t_min, g.log10_t_max, g.step_log10_t),
            cells(g.log10_p_min, g.log10_p_max, g.step_log10_p),
        )
    }

    /// The table on a validated grid.
    fn build(inner: Arc<dyn Eos>, comp: Composition, grid: PremixedGrid) -> Self {
        let g = grid;
        let (cells_t, cells_p) = Self::cells(&g);
        let tiles_t = cells_t.div_ceil(TILE_CELLS);
        let tiles_p = cells_p.div_ceil(TILE_CELLS);
        Self {
            inner,
            comp,
            grid,
            ln_t0: g.log10_t_min * LN_10,
            ln_p0: g.log10_p_min * LN_10,
            h_ln_t: g.step_log10_t * LN_10,
            h_ln_p: g.step_log10_p * LN_10,
            cells_t,
            cells_p,
            tiles_p,
            tiles: (0..tiles_t * tiles_p).map(|_| OnceLock::new()).collect(),
        }
    }

    /// The composition the table is for (other compositions go to the wrapped EOS).
    pub fn composition(&self) -> Composition {
        self.comp
    }

    /// The grid.
    pub fn grid(&self) -> PremixedGrid {
        self.grid
    }

    /// Number of tiles built so far.
    pub fn tiles_built(&self) -> usize {
        self.tiles.iter().filter(|t| t.get().is_some()).count()
    }

    /// Samples the wrapped EOS on tile (`ti`, `tj`) with its halo.
    fn build_tile(&self, ti: usize, tj: usize) -> Tile {
        let n = TILE_NODES;
        let node = |k: usize, tile: usize| (tile * TILE_CELLS + k) as f64 - 1.0;
        let x: Vec<f64> = (0..n)
            .map(|k| self.ln_t0 + node(k, ti) * self.h_ln_t)
            .collect();
        let y: Vec<f64> = (0..n)
            .map(|k| self.ln_p0 + node(k, tj) * self.h_ln_p)
            .collect();
        // Field k, node i·n + j: values; slopes along x = ln T and y = ln P.
        let mut v = vec![vec![f64::NAN; n * n]; 7];
        let mut sx = vec![vec![f64::NAN; n * n]; 4];
        let mut sy = vec![vec![f64::NAN; n * n]; 4];
        let mut any = false;
        for (i, &ln_t) in x.iter().enumerate() {
            for (j, &ln_p) in y.iter().enumerate() {
                let Ok(st) = self.inner.eval_pt(&self.comp, ln_p, ln_t) else {
                    continue;
                };
                any = true;
                let at = i * n + j;
                for (k, q) in [st.ln_rho, st.s, st.u, st.grad_ad].iter().enumerate() {
                    v[k][at] = q.val;
                    sx[k][at] = q.d_ln_t;
                    sy[k][at] = q.d_ln_p;
                }
                v[4][at] = st.cp;
                v[5][at] = st.mu;
                v[6][at] = st.frac_table;
            }
        }
        if !any {
            return None;
        }
        let specs: Vec<FieldSpec> = (0..7)
            .map(|k| FieldSpec {
                values: &v[k],
                slopes: (k < 3).then(|| (&sx[k][..], &sy[k][..])),
            })
            .collect();
        // A tile's axes are strictly increasing and its arrays have matching lengths, so the
        // build cannot fail; if it did, the tile would simply defer to the wrapped EOS.
        // Only the tile's own cells (1 ..= TILE_CELLS; the halo nodes serve the slopes).
        let own = 1..TILE_CELLS + 1;
        let options = BuildOptions {
            window: Some((own.clone(), own)),
            lazy_tile_shift: None,
        };
        TileGrid::build(x, y, &specs, &[0; 7], &options)
            .ok()
            .map(Box::new)
    }

    /// The interpolated state, or `None` where the table does not answer.
    fn lookup(&self, ln_p: f64, ln_t: f64) -> Option<EosState> {
        let gx = (ln_t - self.ln_t0) / self.h_ln_t;
        let gy = (ln_p - self.ln_p0) / self.h_ln_p;
        if !(gx >= 0.0 && gy >= 0.0) {
            return None;
        }
        // Through u32 (cheaper than the saturating f64 → usize): beyond u32::MAX it saturates,
        // far outside the grid either way.
        let (ci, cj) = (gx as u32 as usize, gy as u32 as usize);
        if ci >= self.cells_t || cj >= self.cells_p {
            return None;
        }
        let (tx, ty) = (gx - ci as f64, gy - cj as f64);
        let (ti, tj) = (ci / TILE_CELLS, cj / TILE_CELLS);
        let tile = self
            .tiles
            .get(ti * self.tiles_p + tj)?
            .get_or_init(|| self.build_tile(ti, tj))
            .as_deref()?;
        let mut q = Sample::default();
        let ok = tile.eval_cell(ci % TILE_CELLS + 1, cj % TILE_CELLS + 1, tx, ty, &mut q)?;
        if ok == 0 {
            return None;
        }
        let d = |k: usize| Dpt {
            val: q.f[0][k],
            d_ln_p: q.fy[0][k],
            d_ln_t: q.fx[0][k],
        };
        let (ln_rho, s, u, grad_ad) = (d(0), d(1), d(2), d(3));
        let cp = q.f[1][0];
        let chi_rho = 1.0 / ln_rho.d_ln_p;
        let chi_t = -ln_rho.d_ln_t * chi_rho;
        let p_over_rho_t = (ln_p - ln_rho.val - ln_t).exp();
        let cv = cp - p_over_rho_t * chi_t * chi_t * ln_rho.d_ln_p;
        let gamma1 = chi_rho / (1.0 - chi_t * grad_ad.val);
        // The physical checks of `scvh95::validate`. The interpolated fields are finite by
        // construction (a covered cell has finite node data, hence finite power-form
        // coefficients, evaluated at t ∈ [0, 1)); only the quantities formed from them by
        // division or exp need the finiteness test.
        let physical = chi_rho.is_finite()
            && chi_t.is_finite()
            && cv.is_finite()
            && gamma1.is_finite()
            && cp > cv
            && cv > 0.0
            && grad_ad.val > 0.0
            && grad_ad.val < 1.0
            && chi_rho > 0.0;
        if !physical {
            return None;
        }
        let st = EosState {
            ln_p,
            ln_t,
            ln_rho,
            s,
            u,
            grad_ad,
            chi_rho,
            chi_t,
            cp,
            cv,
            gamma1,
            mu: q.f[1][1],
            // The cubic may overshoot the [0, 1] of its nodes by a little between them.
            frac_table: q.f[1][2].clamp(0.0, 1.0),
        };
        debug_assert!(crate::scvh95::validate(&st).is_ok());
        Some(st)
    }
}

impl Eos for Premixed {
    /// The wrapped EOS's id: the table is a faster evaluation of the same EOS.
    fn id(&self) -> &'static str {
        self.inner.id()
    }

    fn eval_pt(&self, comp: &Composition, ln_p: f64, ln_t: f64) -> Result<EosState, EosError> {
        if *comp == self.comp {
            if let Some(st) = self.lookup(ln_p, ln_t) {
                return Ok(st);
            }
        }
        self.inner.eval_pt(comp, ln_p, ln_t)
    }
}
