//! One parsed table ([`Cms19Grid`]): the published grid's coordinates, the masking of
//! unphysical nodes and the interpolants of ln ρ, ln s and ln u.

use super::error::{parse_err, Cms19Error};
use super::{
    D_LOG10_P, D_LOG10_T, GPA_IN_DYN_CM2, GRID_TOL, LOG10_P_GPA_MIN, LOG10_RHO_MIN_PHYSICAL,
    LOG10_T_MIN, MJ_KG_IN_ERG_G, N_COLUMNS, N_P, N_T,
};
use kelvin_api::math::Grid2;
use kelvin_api::Dpt;

/// One parsed (log T, log P) table with its interpolants.
///
/// Grid axes: x = ln T \[K\] (121 points for a published file), y = ln P \[dyn cm⁻²\] (441
/// points); a sub-grid has fewer (module docs).
#[derive(Debug, Clone)]
pub struct Cms19Grid {
    name: String,
    /// Index in the published grid of the first isotherm (log T = 2 + 0.05 i) and first
    /// pressure (log P \[GPa\] = −9 + 0.05 j).
    i_t0: usize,
    i_p0: usize,
    /// Number of isotherms and of pressures per isotherm.
    n_t: usize,
    n_p: usize,
    /// The rows as printed (log₁₀ units of the file), isotherm-major.
    rows: Vec<[f64; N_COLUMNS]>,
    /// Per node: true when the node is treated as missing (see the module docs).
    masked: Vec<bool>,
    ln_rho: Grid2,
    ln_s: Grid2,
    ln_u: Grid2,
}

/// Values and (ln T, ln P) partials of one table at one point, cgs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cms19Point {
    /// ln ρ with partials.
    pub ln_rho: Dpt,
    /// s \[erg g⁻¹ K⁻¹\] with partials.
    pub s: Dpt,
    /// u \[erg g⁻¹\] with partials.
    pub u: Dpt,
}

/// Why a table could not give a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Miss {
    /// log T outside the table (\[2, 8\] for a published file).
    TRange,
    /// log P outside the table (\[−9, 13\] GPa for a published file).
    PRange,
    /// A corner of the cell is a missing/unphysical node.
    Masked,
}

/// Grid steps per dex (1 / 0.05) of both axes.
const STEPS_PER_DEX: f64 = 20.0;

/// The grid value of log₁₀ T at isotherm `i`, computed as (40 + i)/20: an exact numerator and
/// one rounding, so that it is the double nearest the printed value (2 + 0.05 i can be an ulp
/// off, which would put a node on a sub-grid's edge outside its table).
pub(super) fn grid_log10_t(i: usize) -> f64 {
    (LOG10_T_MIN * STEPS_PER_DEX + i as f64) / STEPS_PER_DEX
}

/// The grid value of log₁₀ P \[GPa\] at pressure index `j`, (−180 + j)/20 (as for T).
pub(super) fn grid_log10_p_gpa(j: usize) -> f64 {
    (LOG10_P_GPA_MIN * STEPS_PER_DEX + j as f64) / STEPS_PER_DEX
}

/// e^q with partials.
fn exp_of(q: Dpt) -> Dpt {
    let v = q.val.exp();
    Dpt {
        val: v,
        d_ln_p: v * q.d_ln_p,
        d_ln_t: v * q.d_ln_t,
    }
}

/// Rules 1–2 of the module docs: a non-finite number or log₁₀ ρ < −8.
fn is_unphysical_row(r: &[f64; N_COLUMNS]) -> bool {
    r.iter().any(|v| !v.is_finite()) || r[2] < LOG10_RHO_MIN_PHYSICAL
}

/// Node slopes df/dx of samples `f` on a uniform grid of spacing `h`, by the three-point rule
/// every kelvin interpolant uses ([`kelvin_api::math::node_slopes`]), so the stability rules
/// 3–4 judge the slopes the interpolants themselves use.
fn uniform_slopes(f: &[f64], h: f64) -> Vec<f64> {
    let x: Vec<f64> = (0..f.len()).map(|i| i as f64 * h).collect();
    kelvin_api::math::node_slopes(&x, f)
}

/// Slopes along T (∂/∂ln T at fixed P) of an isotherm-major field with `n_p` pressures.
fn slopes_along_t(f: &[f64], n_p: usize, h: f64) -> Vec<f64> {
    let n_t = f.len() / n_p;
    let mut out = vec![f64::NAN; f.len()];
    for j in 0..n_p {
        let col: Vec<f64> = (0..n_t).map(|i| f[i * n_p + j]).collect();
        for (i, v) in uniform_slopes(&col, h).into_iter().enumerate() {
            out[i * n_p + j] = v;
        }
    }
    out
}

/// Slopes along P (∂/∂ln P at fixed T) of an isotherm-major field with `n_p` pressures.
fn slopes_along_p(f: &[f64], n_p: usize, h: f64) -> Vec<f64> {
    f.chunks(n_p)
        .flat_map(|row| uniform_slopes(row, h))
        .collect()
}

/// The index of `v` in the published grid `min + step i` (i < n), if `v` is on it.
pub(super) fn grid_index(v: f64, min: f64, step: f64, n: usize) -> Option<usize> {
    let i = ((v - min) / step).round();
    (i >= 0.0 && i < n as f64 && (v - (min + step * i)).abs() <= GRID_TOL).then_some(i as usize)
}

impl Cms19Grid {
    /// Builds the interpolants from the rows (already checked to be the `n_t` × `n_p` block of
    /// the published grid starting at the published indices `first`).
    ///
    /// Only the primary columns (log ρ, log U, log S) are used. The derivative columns are not:
    /// in the helium table they disagree with the tabulated ρ and S themselves (e.g. at
    /// log T = 3.3, log P = 1 \[GPa\] the printed ∂log ρ/∂log P is 0.158 while the tabulated ρ
    /// gives 0.48 by central difference), and the printed ∇_ad is clipped to \[0.1, 0.5\].
    pub(super) fn from_rows(
        name: &str,
        rows: Vec<[f64; N_COLUMNS]>,
        first: (usize, usize),
        shape: (usize, usize),
    ) -> Result<Self, Cms19Error> {
        let ((i_t0, i_p0), (n_t, n_p)) = (first, shape);
        let ln10 = std::f64::consts::LN_10;
        let ln_cgs = MJ_KG_IN_ERG_G.ln();
        let n = rows.len();
        let h_t = D_LOG10_T * ln10;
        let h_p = D_LOG10_P * ln10;
        // Rules 1–2.
        let mut masked: Vec<bool> = rows.iter().map(is_unphysical_row).collect();
        let field = |col: usize, offset: f64, masked: &[bool]| -> Vec<f64> {
            rows.iter()
                .zip(masked)
                .map(|(r, m)| if *m { f64::NAN } else { r[col] * ln10 + offset })
                .collect()
        };
        // Rules 3–4: χ_ρ ≤ 0 or c_p ≤ 0, judged on the slopes of the tabulated ln ρ and ln s.
        let pre_rho = field(2, 0.0, &masked);
        let pre_s = field(4, ln_cgs, &masked);
        let d_rho_d_p = slopes_along_p(&pre_rho, n_p, h_p);
        let d_s_d_t = slopes_along_t(&pre_s, n_p, h_t);
        for k in 0..n {
            let stable = d_rho_d_p[k] > 0.0 && d_s_d_t[k] > 0.0;
            if !stable {
                masked[k] = true;
            }
        }
        let f_rho = field(2, 0.0, &masked);
        let f_s = field(4, ln_cgs, &masked);
        let f_u = field(3, ln_cgs, &masked);
        let x: Vec<f64> = (i_t0..i_t0 + n_t).map(|i| grid_log10_t(i) * ln10).collect();
        let y: Vec<f64> = (i_p0..i_p0 + n_p)
            .map(|j| grid_log10_p_gpa(j) * ln10 + GPA_IN_DYN_CM2.ln())
            .collect();
        let grid = |f: Vec<f64>, what: &str| {
            Grid2::new(x.clone(), y.clone(), f)
                .map_err(|e| parse_err(name, 0, format!("building the {what} interpolant: {e}")))
        };
        Ok(Self {
            name: name.to_string(),
            i_t0,
            i_p0,
            n_t,
            n_p,
            ln_rho: grid(f_rho, "ln rho")?,
            ln_s: grid(f_s, "ln s")?,
            ln_u: grid(f_u, "ln u")?,
            rows,
            masked,
        })
    }

    /// The name given at parse time (file path or label).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Position in `rows` of the node with published indices (i_t, i_p), if the table has it.
    fn offset(&self, i_t: usize, i_p: usize) -> Option<usize> {
        let (it, ip) = (i_t.checked_sub(self.i_t0)?, i_p.checked_sub(self.i_p0)?);
        (it < self.n_t && ip < self.n_p).then_some(it * self.n_p + ip)
    }

    /// The row of isotherm `i_t` (0-based index in the published grid, log T = 2 + 0.05 i_t)
    /// and pressure `i_p` (0-based, log P\[GPa\] = −9 + 0.05 i_p), as printed in the file;
    /// `None` outside the table.
    pub fn raw_row(&self, i_t: usize, i_p: usize) -> Option<&[f64; N_COLUMNS]> {
        self.offset(i_t, i_p).map(|k| &self.rows[k])
    }

    /// Whether node (i_t, i_p) (published-grid indices) is treated as missing (module docs,
    /// rules 1–4); false outside the table.
    pub fn is_masked(&self, i_t: usize, i_p: usize) -> bool {
        self.offset(i_t, i_p).is_some_and(|k| self.masked[k])
    }

    /// The range of log₁₀ T \[K\] of the table's isotherms, (2, 8) for a published file.
    pub fn log10_t_range(&self) -> (f64, f64) {
        (
            grid_log10_t(self.i_t0),
            grid_log10_t(self.i_t0 + self.n_t - 1),
        )
    }

    /// The range of log₁₀ P \[GPa\] of the table's rows, (−9, 13) for a published file.
    pub fn log10_p_gpa_range(&self) -> (f64, f64) {
        (
            grid_log10_p_gpa(self.i_p0),
            grid_log10_p_gpa(self.i_p0 + self.n_p - 1),
        )
    }

    /// Whether the table is the whole published grid (121 × 441) rather than a sub-grid.
    pub fn is_full_grid(&self) -> bool {
        (self.n_t, self.n_p) == (N_T, N_P)
    }

    /// Number of nodes treated as missing.
    pub fn n_masked(&self) -> usize {
        self.masked.iter().filter(|m| **m).count()
    }

    /// Checks the axis ranges, then evaluates one interpolant as a [`Dpt`].
    fn eval_grid(&self, grid: &Grid2, ln_p: f64, ln_t: f64) -> Result<Dpt, Miss> {
        let ax = grid.x_axis();
        let ay = grid.y_axis();
        if !(ln_t >= ax.min() && ln_t <= ax.max()) {
            return Err(Miss::TRange);
        }
        if !(ln_p >= ay.min() && ln_p <= ay.max()) {
            return Err(Miss::PRange);
        }
        grid.eval(ln_t, ln_p)
            .map(|(v, d_t, d_p)| Dpt {
                val: v,
                d_ln_p: d_p,
                d_ln_t: d_t,
            })
            .ok_or(Miss::Masked)
    }

    /// s \[erg g⁻¹ K⁻¹\] with partials, from the ln s interpolant.
    pub(super) fn eval_s(&self, ln_p: f64, ln_t: f64) -> Result<Dpt, Miss> {
        self.eval_grid(&self.ln_s, ln_p, ln_t).map(exp_of)
    }

    /// Interpolates ln ρ, s, u at (ln P \[dyn cm⁻²\], ln T \[K\]).
    pub(super) fn eval(&self, ln_p: f64, ln_t: f64) -> Result<Cms19Point, Miss> {
        Ok(Cms19Point {
            ln_rho: self.eval_grid(&self.ln_rho, ln_p, ln_t)?,
            s: self.eval_s(ln_p, ln_t)?,
            u: self.eval_grid(&self.ln_u, ln_p, ln_t).map(exp_of)?,
        })
    }

    /// Values and partials at (ln P \[dyn cm⁻²\], ln T \[K\]), or `None` outside the table or in a
    /// cell with a missing corner.
    pub fn point(&self, ln_p: f64, ln_t: f64) -> Option<Cms19Point> {
        self.eval(ln_p, ln_t).ok()
    }
}
