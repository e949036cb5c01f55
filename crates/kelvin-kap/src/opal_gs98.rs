//! `opal_gs98`: OPAL Type 1 Rosseland-mean opacities for the Grevesse & Sauval (1998) metal mix
//! (Iglesias & Rogers 1996, ApJ 464, 943), the high-temperature tables of MESA r7623's `gs98`
//! set (docs/physics-params.md §5b).
//!
//! Six tables are embedded, X = 0.70, 0.80 × Z = 0.02, 0.03, 0.04, each on 70 log10 T
//! (3.75–8.70) × 19 log10 R (−8…+1), missing entries (high R at log T ≥ 7.2) left missing.
//! Each table is interpolated C¹ in (log R, log T) by the shared bicubic Hermite kernel; the
//! composition enters by interpolation **linear in log10 κ**, first in Z between the two
//! bracketing Z tables (as MESA does: "linear in Z"), then in X between X = 0.70 and 0.80
//! (MESA interpolates cubically in X over its ten X tables; with two tables here it is linear).
//! The composition must lie in X ∈ [0.70, 0.80], Z ∈ [0.02, 0.04] (else `InvalidInput`):
//! CR16's X = 0.72, Z = 0.03 does. For one chosen composition the six tables can be combined
//! once into a single table ([`OpalGs98::with_cache`]); because the Hermite interpolant is
//! linear in the node values, this gives the same κ and partials (to rounding) as combining the
//! six interpolants, at one sixth of the cost (all six tables have the same missing entries).

use crate::table::{parse_opal_txt, KapTable};
use crate::{check_input, check_output, log10_r_t, LogKap};
use kelvin_api::{Composition, KapError, KapState, Opacity};

/// Hydrogen mass fractions of the embedded tables.
pub const OPAL_X: [f64; 2] = [0.70, 0.80];
/// Metal mass fractions of the embedded tables.
pub const OPAL_Z: [f64; 3] = [0.02, 0.03, 0.04];

/// (file name, text) of the embedded tables, indexed `[ix][iz]` as [`OPAL_X`], [`OPAL_Z`].
pub const OPAL_GS98_FILES: [[(&str, &str); 3]; 2] = [
    [
        (
            "opal_gs98_X0.70_Z0.02.txt",
            include_str!("../data/opal_gs98_X0.70_Z0.02.txt"),
        ),
        (
            "opal_gs98_X0.70_Z0.03.txt",
            include_str!("../data/opal_gs98_X0.70_Z0.03.txt"),
        ),
        (
            "opal_gs98_X0.70_Z0.04.txt",
            include_str!("../data/opal_gs98_X0.70_Z0.04.txt"),
        ),
    ],
    [
        (
            "opal_gs98_X0.80_Z0.02.txt",
            include_str!("../data/opal_gs98_X0.80_Z0.02.txt"),
        ),
        (
            "opal_gs98_X0.80_Z0.03.txt",
            include_str!("../data/opal_gs98_X0.80_Z0.03.txt"),
        ),
        (
            "opal_gs98_X0.80_Z0.04.txt",
            include_str!("../data/opal_gs98_X0.80_Z0.04.txt"),
        ),
    ],
];

/// Slack on the composition range for rounding in X = 1 − Y − Z.
const COMP_SLACK: f64 = 1e-12;

/// The OPAL GS98 Type 1 tables (id `opal_gs98`). Outside them: `OutOfDomain`.
#[derive(Debug, Clone, PartialEq)]
pub struct OpalGs98 {
    /// Indexed `[ix][iz]`.
    tables: Vec<Vec<KapTable>>,
    /// (X, Z, the combined table) for one composition.
    cache: Option<(f64, f64, KapTable)>,
}

/// Interpolation weights: up to four (ix, iz, weight) with weights summing to 1.
type Weights = [(usize, usize, f64); 4];

impl OpalGs98 {
    /// Parses the six embedded tables.
    pub fn new() -> Result<Self, KapError> {
        let mut tables = Vec::with_capacity(2);
        for (ix, row) in OPAL_GS98_FILES.iter().enumerate() {
            let mut r = Vec::with_capacity(3);
            for (iz, (name, text)) in row.iter().enumerate() {
                r.push(parse_opal_txt(name, text, OPAL_X[ix], OPAL_Z[iz])?);
            }
            tables.push(r);
        }
        Ok(Self {
            tables,
            cache: None,
        })
    }

    /// As [`OpalGs98::new`], with the tables combined once for composition (`x`, `z`); calls at
    /// exactly that X and Z then evaluate one table instead of up to four.
    pub fn with_cache(x: f64, z: f64) -> Result<Self, KapError> {
        let mut s = Self::new()?;
        let w = Self::weights(x, z)?;
        let base = &s.tables[0][0];
        let (nt, nr) = (base.log10_t().len(), base.log10_r().len());
        let mut vals = vec![0.0; nt * nr];
        for &(ix, iz, wk) in &w {
            if wk == 0.0 {
                continue;
            }
            let t = &s.tables[ix][iz];
            if t.log10_t() != base.log10_t() || t.log10_r() != base.log10_r() {
                return Err(KapError::Table {
                    table: t.name().to_string(),
                    line: 0,
                    reason: "grid differs from opal_gs98_X0.70_Z0.02.txt".into(),
                });
            }
            for i in 0..nt {
                for j in 0..nr {
                    vals[i * nr + j] += wk * t.node(i, j);
                }
            }
        }
        let name = format!("opal_gs98 combined for X = {x}, Z = {z}");
        let combined = KapTable::from_nodes(
            &name,
            x,
            z,
            base.log10_t().to_vec(),
            base.log10_r().to_vec(),
            vals,
        )?;
        s.cache = Some((x, z, combined));
        Ok(s)
    }

    /// The embedded table for X = `OPAL_X[ix]`, Z = `OPAL_Z[iz]` (`None` out of range).
    pub fn table(&self, ix: usize, iz: usize) -> Option<&KapTable> {
        self.tables.get(ix).and_then(|r| r.get(iz))
    }

    /// `InvalidInput` unless X ∈ [0.70, 0.80] and Z ∈ [0.02, 0.04] (the embedded tables).
    pub fn check_composition(comp: &Composition) -> Result<(), KapError> {
        Self::weights(comp.x, comp.z).map(|_| ())
    }

    /// Weights of the linear-in-log κ interpolation in Z, then X (see the module docs).
    fn weights(x: f64, z: f64) -> Result<Weights, KapError> {
        let kap = "opal_gs98";
        if !(OPAL_X[0] - COMP_SLACK..=OPAL_X[1] + COMP_SLACK).contains(&x) {
            return Err(KapError::InvalidInput {
                kap,
                what: "composition x (the embedded OPAL GS98 tables span X = 0.70-0.80)",
                value: x,
            });
        }
        if !(OPAL_Z[0] - COMP_SLACK..=OPAL_Z[2] + COMP_SLACK).contains(&z) {
            return Err(KapError::InvalidInput {
                kap,
                what: "composition z (the embedded OPAL GS98 tables span Z = 0.02-0.04)",
                value: z,
            });
        }
        let tx = ((x - OPAL_X[0]) / (OPAL_X[1] - OPAL_X[0])).clamp(0.0, 1.0);
        let iz = usize::from(z > OPAL_Z[1]);
        let tz = ((z - OPAL_Z[iz]) / (OPAL_Z[iz + 1] - OPAL_Z[iz])).clamp(0.0, 1.0);
        Ok([
            (0, iz, (1.0 - tx) * (1.0 - tz)),
            (0, iz + 1, (1.0 - tx) * tz),
            (1, iz, tx * (1.0 - tz)),
            (1, iz + 1, tx * tz),
        ])
    }

    /// log10 κ and partials at (log10 R, log10 T); `Ok(None)` outside the tables or in a cell
    /// with a missing entry; `Err` for a composition outside the tables.
    #[inline]
    pub(crate) fn eval_log(
        &self,
        comp: &Composition,
        log10_r: f64,
        log10_t: f64,
    ) -> Result<Option<LogKap>, KapError> {
        if let Some((x, z, t)) = &self.cache {
            if *x == comp.x && *z == comp.z {
                return Ok(t
                    .eval(log10_r, log10_t)
                    .map(|(f, f_u, f_v)| LogKap { f, f_u, f_v }));
            }
        }
        let w = Self::weights(comp.x, comp.z)?;
        let mut out = LogKap {
            f: 0.0,
            f_u: 0.0,
            f_v: 0.0,
        };
        for (ix, iz, wk) in w {
            if wk == 0.0 {
                continue;
            }
            let Some((f, f_u, f_v)) = self.tables[ix][iz].eval(log10_r, log10_t) else {
                return Ok(None);
            };
            out.f += wk * f;
            out.f_u += wk * f_u;
            out.f_v += wk * f_v;
        }
        Ok(Some(out))
    }

    /// The tables' range as an `OutOfDomain` error at (log10 R, log10 T).
    pub(crate) fn domain_error(kap: &'static str, log10_r: f64, log10_t: f64) -> KapError {
        KapError::OutOfDomain {
            kap,
            log10_rho: log10_r + 3.0 * log10_t - 18.0,
            log10_t,
            reason: format!(
                "OPAL GS98: log10 R = {log10_r:.4} outside -8..1, log10 T outside 3.75..8.70, \
                 or a cell with a missing table entry"
            ),
        }
    }

    /// κ at linear ρ [g cm⁻³] and T \[K\] (rejects ρ ≤ 0, T ≤ 0).
    pub fn kappa_rho_t(&self, comp: &Composition, rho: f64, t: f64) -> Result<KapState, KapError> {
        let (ln_rho, ln_t) = crate::ln_of_rho_t(self.id(), rho, t)?;
        self.kappa(comp, ln_rho, ln_t)
    }
}

impl Opacity for OpalGs98 {
    fn id(&self) -> &'static str {
        "opal_gs98"
    }

    /// Table value interpolated in X and Z; `frac_lowt` = 0.
    fn kappa(&self, comp: &Composition, ln_rho: f64, ln_t: f64) -> Result<KapState, KapError> {
        check_input(self.id(), comp, ln_rho, ln_t)?;
        let (u, v) = log10_r_t(ln_rho, ln_t);
        let lk = self
            .eval_log(comp, u, v)?
            .ok_or_else(|| Self::domain_error(self.id(), u, v))?;
        check_output(self.id(), lk.to_state(0.0), ln_rho, ln_t)
    }
}
