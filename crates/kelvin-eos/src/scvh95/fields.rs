//! The per-species interpolants: the tabulated columns (with the low-T and cold dense
//! extensions) as grid fields, the joint `H_TAB_I` + `HE_TAB_I` grid, and read access to
//! one species' fields of a sample.

use super::data::{HE_NAME, H_I_NAME};
use super::extend::{extend_cold_dense, extend_low_t, COLD_DENSE_EXTENSION_ISOTHERMS};
use super::grid::{slopes_2d, BuildOptions, FieldSpec, MultiGrid, Sample, LANES};
use super::parse::*;
use kelvin_api::EosError;

/// The SCvH interpolants form their cells' coefficients per tile of 8 × 8 cells on first use:
/// a track touches a fraction of the (log T, log P) plane, and a process then neither forms
/// nor pages in the rest (≈ 13 MB formed at once).
const LAZY: BuildOptions = BuildOptions {
    window: None,
    lazy_tile_shift: Some(3),
};

/// Particles and free electrons per nucleus from the two concentration columns.
/// Hydrogen (concentrations per particle, electrons included, as SCvH95 define them):
/// N/N_p = 2/(1 + X_H + 3 X_H2), N_e/N_p = (1 − X_H2 − X_H)/(1 + X_H + 3 X_H2).
/// Helium: N/N_α = 3/(1 + 2 X_He + X_He+), N_e/N_α = (2 − 2 X_He − X_He+)/(1 + 2 X_He + X_He+).
fn counts(is_h: bool, x_mol: f64, x_atom: f64) -> (f64, f64) {
    if is_h {
        let d = 1.0 + x_atom + 3.0 * x_mol;
        (2.0 / d, (1.0 - x_mol - x_atom).max(0.0) / d)
    } else {
        let d = 1.0 + 2.0 * x_mol + x_atom;
        (3.0 / d, (2.0 - 2.0 * x_mol - x_atom).max(0.0) / d)
    }
}

// Field indices of the per-species grid: the fields evaluated with their gradient first
// (`F_LRHO..NFD`), then those needed as values only.
pub(super) const F_LRHO: usize = 0;
pub(super) const F_LS: usize = 1;
pub(super) const F_LU: usize = 2;
pub(super) const F_DST: usize = 3;
pub(super) const F_DSP: usize = 4;
pub(super) const F_A: usize = 5;
pub(super) const F_E: usize = 6;
pub(super) const F_DAT: usize = 7;
pub(super) const F_DAP: usize = 8;
pub(super) const F_DET: usize = 9;
pub(super) const F_DEP: usize = 10;
pub(super) const F_DRT: usize = 11;
pub(super) const F_DRP: usize = 12;
/// Fields per species.
pub(super) const NF: usize = 13;
/// Fields per species evaluated with their gradient.
const NFD: usize = 11;
/// Fields of the joint H + He grid (`H_TAB_I` and `HE_TAB_I` share their (log T, log P)
/// grid): `[H gradient fields | He gradient fields | H value fields | He value fields]`.
pub(super) const NF2: usize = 2 * NF;
/// Gradient fields of the joint grid.
const NFD2: usize = 2 * NFD;
/// Chunks of [`grid::LANES`] fields of a single-species grid (13 fields, padded to 16), and
/// the chunks evaluated with their gradient (fields 0..12 ⊇ the 11 gradient fields).
pub(super) const NCH1: usize = NF.div_ceil(LANES);
pub(super) const NCHD1: usize = NFD.div_ceil(LANES);
/// The same for the joint grid (26 fields padded to 28; gradients for fields 0..24).
const NCH2: usize = NF2.div_ceil(LANES);
const NCHD2: usize = NFD2.div_ceil(LANES);

/// One species table on its own grid (x = log10 T, y = log10 P).
#[derive(Debug, Clone)]
pub(super) struct SpeciesTable {
    pub(super) name: &'static str,
    pub(super) grid: MultiGrid<NCH1, NCHD1>,
}

/// `H_TAB_I` and `HE_TAB_I` on their common grid: one cell lookup and one set of basis
/// weights serve both species. Coverage group 0 is hydrogen, 1 helium.
#[derive(Debug, Clone)]
pub(super) struct JointTable {
    pub(super) grid: MultiGrid<NCH2, NCHD2>,
}

/// The fields of one species at the grid nodes, before the interpolant is built.
struct SpeciesFields {
    name: &'static str,
    x: Vec<f64>,
    y: Vec<f64>,
    fields: Vec<Vec<f64>>,
    du_dt: Vec<f64>,
    du_dp: Vec<f64>,
    /// Per node: true where the value comes from an extension, not the table.
    synthetic: Vec<bool>,
}

impl SpeciesFields {
    fn build(name: &'static str, raw: &RawTable, is_h: bool) -> Self {
        let nx = raw.isotherms.len();
        let ny = raw
            .isotherms
            .iter()
            .map(|i| i.rows.len())
            .max()
            .unwrap_or(0);
        let x: Vec<f64> = raw.isotherms.iter().map(|i| i.log10_t).collect();
        let y: Vec<f64> = (0..ny)
            .map(|j| raw.log10_p_first + raw.log10_p_step * j as f64)
            .collect();
        let mut fields = vec![vec![f64::NAN; nx * ny]; NF];
        for (i, iso) in raw.isotherms.iter().enumerate() {
            for (j, r) in iso.rows.iter().enumerate() {
                let n = i * ny + j;
                let (a, e) = counts(is_h, r[COL_X_MOL], r[COL_X_ATOM]);
                fields[F_LRHO][n] = r[COL_LOG_RHO];
                fields[F_LS][n] = r[COL_LOG_S];
                fields[F_LU][n] = r[COL_LOG_U];
                fields[F_DRT][n] = r[COL_DRHO_DT];
                fields[F_DRP][n] = r[COL_DRHO_DP];
                fields[F_DST][n] = r[COL_DS_DT];
                fields[F_DSP][n] = r[COL_DS_DP];
                fields[F_A][n] = a;
                fields[F_E][n] = e;
            }
        }
        // d log U / d log T|P and d log U / d log P|T from du = T ds + (P/ρ) d ln ρ with the
        // tabulated ρ and S derivatives (SCvH95 give no U derivative columns).
        let mut du_dt = vec![f64::NAN; nx * ny];
        let mut du_dp = vec![f64::NAN; nx * ny];
        for (i, iso) in raw.isotherms.iter().enumerate() {
            for (j, r) in iso.rows.iter().enumerate() {
                let n = i * ny + j;
                let t = 10f64.powf(iso.log10_t);
                let ts = t * 10f64.powf(r[COL_LOG_S]);
                let p_rho = 10f64.powf(r[COL_LOG_P] - r[COL_LOG_RHO]);
                let u = 10f64.powf(r[COL_LOG_U]);
                du_dt[n] = (ts * r[COL_DS_DT] + p_rho * r[COL_DRHO_DT]) / u;
                du_dp[n] = (ts * r[COL_DS_DP] + p_rho * r[COL_DRHO_DP]) / u;
            }
        }
        let (x, mut fields, mut du_dt, mut du_dp, mut synthetic) =
            extend_low_t(is_h, &x, &y, &fields, &du_dt, &du_dp);
        let nx = x.len();
        extend_cold_dense(
            &y,
            nx,
            &mut fields,
            &mut du_dt,
            &mut du_dp,
            &mut synthetic,
            COLD_DENSE_EXTENSION_ISOTHERMS,
        );
        // The concentrations have no derivative columns: their node slopes (the same ones the
        // interpolant of a, e uses) become fields of their own, so the response functions get
        // C¹ mixing-entropy derivatives.
        fields[F_DAT] = slopes_2d(&x, &y, &fields[F_A], 0);
        fields[F_DAP] = slopes_2d(&x, &y, &fields[F_A], 1);
        fields[F_DET] = slopes_2d(&x, &y, &fields[F_E], 0);
        fields[F_DEP] = slopes_2d(&x, &y, &fields[F_E], 1);
        // log ρ, log S and log U are Hermite-interpolated with their tabulated derivatives as
        // node slopes, so the exact partials of ρ, s, u equal the table's derivative columns at
        // the nodes (three-point slopes would smear the sharp H2-dissociation features across
        // the 0.08-dex isotherm spacing).
        SpeciesFields {
            name,
            x,
            y,
            fields,
            du_dt,
            du_dp,
            synthetic,
        }
    }

    /// Table share of each node: 1 tabulated, 0 extension, NaN no entry.
    fn table_share(&self) -> Vec<f64> {
        self.fields[F_LRHO]
            .iter()
            .zip(&self.synthetic)
            .map(|(v, &syn)| match (v.is_nan(), syn) {
                (true, _) => f64::NAN,
                (false, true) => 0.0,
                (false, false) => 1.0,
            })
            .collect()
    }

    /// Field `f` with its node slopes: log ρ, log S and log U are Hermite-interpolated with
    /// their tabulated derivatives as node slopes, so the exact partials of ρ, s, u equal the
    /// table's derivative columns at the nodes (three-point slopes would smear the sharp
    /// H2-dissociation features across the 0.08-dex isotherm spacing).
    fn spec(&self, f: usize) -> FieldSpec<'_> {
        let fl = &self.fields;
        FieldSpec {
            values: &fl[f],
            slopes: match f {
                F_LRHO => Some((&fl[F_DRT][..], &fl[F_DRP][..])),
                F_LS => Some((&fl[F_DST][..], &fl[F_DSP][..])),
                F_LU => Some((&self.du_dt[..], &self.du_dp[..])),
                _ => None,
            },
        }
    }

    fn grid_error(&self, e: impl std::fmt::Display) -> EosError {
        EosError::Table {
            table: self.name.to_string(),
            line: 0,
            reason: format!("grid: {e}"),
        }
    }
}

impl SpeciesTable {
    pub(super) fn build(name: &'static str, raw: &RawTable, is_h: bool) -> Result<Self, EosError> {
        let sf = SpeciesFields::build(name, raw, is_h);
        let mut spec: Vec<FieldSpec> = (0..NF).map(|f| sf.spec(f)).collect();
        let share = sf.table_share();
        let zeros = vec![0.0; share.len()];
        spec.push(share_spec(&share, &zeros));
        let grid = MultiGrid::build(sf.x.clone(), sf.y.clone(), &spec, &[0; NF + 1], &LAZY)
            .map_err(|e| sf.grid_error(e))?;
        Ok(Self { name, grid })
    }

    #[inline]
    pub(super) fn sample(&self, log_t: f64, log_p: f64) -> Option<Sample<NCH1, NCHD1>> {
        let mut q = Sample::default();
        (self.grid.eval(log_t, log_p, &mut q)? == 1).then_some(q)
    }
}

/// The table-share field: node values 1 (tabulated) / 0 (extension) with zero node slopes,
/// so the Hermite interpolant is a convex combination of them, 1 in a fully tabulated cell
/// and 0 in a fully extended one.
fn share_spec<'a>(share: &'a [f64], zeros: &'a [f64]) -> FieldSpec<'a> {
    FieldSpec {
        values: share,
        slopes: Some((zeros, zeros)),
    }
}

/// Index in the joint grid of field `f` of species `s` (0 = H, 1 = He).
const fn joint_index(s: usize, f: usize) -> usize {
    if f < NFD {
        s * NFD + f
    } else {
        NFD2 + s * (NF - NFD) + (f - NFD)
    }
}

impl JointTable {
    pub(super) fn build(h: &RawTable, he: &RawTable) -> Result<Self, EosError> {
        let h = SpeciesFields::build(H_I_NAME, h, true);
        let he = SpeciesFields::build(HE_NAME, he, false);
        if h.x != he.x || h.y != he.y {
            return Err(he.grid_error(format!(
                "the (log T, log P) grid differs from that of {}",
                h.name
            )));
        }
        let mut spec = Vec::with_capacity(NF2);
        let mut group = [0u8; NF2];
        for (k, gk) in group.iter_mut().enumerate() {
            // The inverse of `joint_index`.
            let (s, f) = if k < NFD2 {
                (k / NFD, k % NFD)
            } else {
                ((k - NFD2) / (NF - NFD), NFD + (k - NFD2) % (NF - NFD))
            };
            spec.push(if s == 0 { h.spec(f) } else { he.spec(f) });
            *gk = s as u8;
        }
        // Table share: 0 where either species' node is an extension; where hydrogen has no
        // node, helium's (the field belongs to hydrogen's coverage group).
        let share: Vec<f64> = h
            .table_share()
            .iter()
            .zip(he.table_share())
            .map(|(&a, b)| if a.is_nan() { b } else { a.min(b.max(0.0)) })
            .collect();
        let zeros = vec![0.0; share.len()];
        spec.push(share_spec(&share, &zeros));
        let mut group = group.to_vec();
        group.push(0);
        let grid = MultiGrid::build(h.x.clone(), h.y.clone(), &spec, &group, &LAZY)
            .map_err(|e| h.grid_error(e))?;
        Ok(Self { grid })
    }
}

/// Read access to one species' fields inside a (single or joint) grid sample.
#[derive(Clone, Copy)]
pub(super) struct View<'a, const NCH: usize, const NCHD: usize> {
    pub(super) q: &'a Sample<NCH, NCHD>,
    /// Species index (0 in a single-species sample).
    pub(super) s: usize,
}

impl<const NCH: usize, const NCHD: usize> View<'_, NCH, NCHD> {
    /// (chunk, lane) of field `f`.
    #[inline(always)]
    fn index(&self, f: usize) -> (usize, usize) {
        let k = if NCH == NCH1 {
            f
        } else {
            joint_index(self.s, f)
        };
        (k / LANES, k % LANES)
    }
    #[inline(always)]
    pub(super) fn f(&self, f: usize) -> f64 {
        let (c, l) = self.index(f);
        self.q.f[c][l]
    }
    /// Share of tabulated (not extended) nodes in the interpolant at this point, in [0, 1].
    #[inline(always)]
    pub(super) fn table_share(&self) -> f64 {
        let k = if NCH == NCH1 { NF } else { NF2 };
        self.q.f[k / LANES][k % LANES].clamp(0.0, 1.0)
    }
    #[inline(always)]
    pub(super) fn fx(&self, f: usize) -> f64 {
        let (c, l) = self.index(f);
        self.q.fx[c][l]
    }
    #[inline(always)]
    pub(super) fn fy(&self, f: usize) -> f64 {
        let (c, l) = self.index(f);
        self.q.fy[c][l]
    }
}
