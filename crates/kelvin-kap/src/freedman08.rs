//! `freedman08`: the low-temperature Rosseland-mean opacities of Freedman, Marley & Lodders
//! (2008, ApJS 174, 504) with the 2011 updates, as MESA ships them
//! (`kap_data/lowT_Freedman11_z0.02.data`, [M/H] = 0, labelled Z = 0.02;
//! docs/physics-params.md §5b).
//!
//! The table is on 125 log10 T (1.88–4.50) × 86 log10 R (−8…9, R = ρ/T6³) and is interpolated
//! C¹ with the shared bicubic Hermite kernel. It has no X dependence (a single X entry).
//!
//! **Metallicity.** Only the [M/H] = 0 table is available here. MESA r7623 would have
//! interpolated between its Z = 0.02 ([M/H] = 0) and Z = 0.04 ([M/H] = +0.3) tables; for
//! CR16's Z = 0.03 that is [M/H] ≈ +0.15…+0.18 dex. [`FreedmanZScaling`] chooses how to stand in
//! for the missing tables: by default log10 κ is shifted by the metallicity term of the
//! Freedman et al. (2014) fit, eq. (5): Δ log10 κ = c13 [M/H] (½ + atan((log T − 2.5)/0.2)/π),
//! c13 = 0.8321, with [M/H] = log10(Z/0.02) (MESA r7623's labels). This is eq. (5)'s own
//! metallicity term; eq. (4) scales as c6 [M/H] with c6 = 0.843, so where κ_lowP dominates the
//! shift differs from the full fit's response log10[κ_fit([M/H])/κ_fit(0)]: by at most
//! 0.018 dex at [M/H] = 0.176 over the fit's T = 75–4000 K, P = 1–3×10⁸ dyn cm⁻² (tested).
//! Being a function of T alone it needs no pressure.
//! Above 4000 K (the fit's and the raw table's limit) the same shift is applied unchanged.
//!
//! **Caveat (found in the data).** The table's entries stop changing outside the range of the
//! raw Freedman (T, P) points (T ≤ 4000 K, i.e. log T ≤ 3.60; P ≤ 3×10⁸ dyn cm⁻²): they are
//! constant in log R at low R (e.g. log10 κ = −7.98 at log T = 1.88 for log R ≤ 2.8) and at high
//! R (log10 κ = 0.49 = log10 of the raw κ_R at 4000 K, 3×10⁸ dyn cm⁻², for log T ≥ 3.6,
//! log R ≳ 5), and above log T = 3.6 they nearly repeat the 4000 K values at fixed ρ (to
//! ≲ 0.03 dex at log T = 4.0). MESA's
//! preprocessor evidently held the nearest raw value (its 2011 input files were not seen). kelvin
//! uses the table exactly as MESA did.

use crate::freedman14::{met_of, met_term_high_p, Z_SOLAR_LODDERS03, Z_SOLAR_MESA_R7623};
use crate::table::{parse_mesa_kap, KapTable};
use crate::{check_input, check_output, log10_r_t, LogKap};
use kelvin_api::{Composition, KapError, KapState, Opacity};
use serde::{Deserialize, Serialize};

/// The embedded MESA table text (see `data/README.md`).
pub const LOWT_FREEDMAN11_Z002: &str = include_str!("../data/lowT_Freedman11_z0.02.data");
/// File name of the embedded table, used in error messages.
pub const LOWT_TABLE_NAME: &str = "lowT_Freedman11_z0.02.data";

/// How the single [M/H] = 0 Freedman table is scaled to the envelope's Z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FreedmanZScaling {
    /// No scaling: the [M/H] = 0 table at every Z (what MESA gives at Z = 0.02 exactly).
    Unscaled,
    /// Shift by the Freedman et al. (2014) eq. (5) metallicity term with
    /// [M/H] = log10(Z / 0.02): MESA r7623's labelling (Z = 0.02 ≙ [M/H] = 0). At CR16's
    /// Z = 0.03, [M/H] = +0.176 and Δ log10 κ = +0.068, +0.129, +0.137 at 300, 1000, 3000 K.
    /// Default (closest to what
    /// MESA r7623 did with its Z = 0.02 and 0.04 tables at Z = 0.03).
    #[default]
    Freedman14MesaLabels,
    /// The same shift with [M/H] = log10(Z / 0.0148) (Lodders 2003 labels, the 2026 MESA fix);
    /// at Z = 0.03, [M/H] = +0.307. Postdates r7623.
    Freedman14Lodders03,
}

impl FreedmanZScaling {
    /// The Z that the table's [M/H] = 0 stands for, or `None` when unscaled.
    pub fn z_solar(self) -> Option<f64> {
        match self {
            Self::Unscaled => None,
            Self::Freedman14MesaLabels => Some(Z_SOLAR_MESA_R7623),
            Self::Freedman14Lodders03 => Some(Z_SOLAR_LODDERS03),
        }
    }
}

/// The Freedman (2008/2011) low-T table (id `freedman08`). Outside the table: `OutOfDomain`.
#[derive(Debug, Clone, PartialEq)]
pub struct Freedman08 {
    table: KapTable,
    z_scaling: FreedmanZScaling,
}

impl Freedman08 {
    /// Parses the embedded table.
    pub fn new(z_scaling: FreedmanZScaling) -> Result<Self, KapError> {
        Ok(Self::from_table(
            parse_mesa_kap(LOWT_TABLE_NAME, LOWT_FREEDMAN11_Z002)?,
            z_scaling,
        ))
    }

    /// Uses an already parsed table (e.g. another MESA low-T table).
    pub fn from_table(table: KapTable, z_scaling: FreedmanZScaling) -> Self {
        Self { table, z_scaling }
    }

    /// The table.
    pub fn table(&self) -> &KapTable {
        &self.table
    }

    /// The metallicity scaling in use.
    pub fn z_scaling(&self) -> FreedmanZScaling {
        self.z_scaling
    }

    /// [M/H] of `z` relative to the table (0 when unscaled; error for Z ≤ 0 when scaled).
    pub fn met(&self, z: f64) -> Result<f64, KapError> {
        match self.z_scaling.z_solar() {
            None => Ok(0.0),
            Some(z_solar) => met_of(self.id(), z, z_solar),
        }
    }

    /// log10 κ and partials in (log10 R, log10 T) at [M/H] = `met`, or `None` outside the table.
    #[inline]
    pub(crate) fn eval_log(&self, met: f64, log10_r: f64, log10_t: f64) -> Option<LogKap> {
        let (f, f_u, f_v) = self.table.eval(log10_r, log10_t)?;
        if met == 0.0 {
            return Some(LogKap { f, f_u, f_v });
        }
        let (m, m_v) = met_term_high_p(log10_t);
        Some(LogKap {
            f: f + met * m,
            f_u,
            f_v: f_v + met * m_v,
        })
    }

    /// The table's range as an `OutOfDomain` error at (log10 R, log10 T).
    pub(crate) fn domain_error(&self, kap: &'static str, log10_r: f64, log10_t: f64) -> KapError {
        let (r, t) = (self.table.log10_r(), self.table.log10_t());
        KapError::OutOfDomain {
            kap,
            log10_rho: log10_r + 3.0 * log10_t - 18.0,
            log10_t,
            reason: format!(
                "{}: log10 R = {log10_r:.4} outside {}..{} or log10 T outside {}..{}",
                self.table.name(),
                r[0],
                r[r.len() - 1],
                t[0],
                t[t.len() - 1]
            ),
        }
    }

    /// κ at linear ρ [g cm⁻³] and T \[K\] (rejects ρ ≤ 0, T ≤ 0).
    pub fn kappa_rho_t(&self, comp: &Composition, rho: f64, t: f64) -> Result<KapState, KapError> {
        let (ln_rho, ln_t) = crate::ln_of_rho_t(self.id(), rho, t)?;
        self.kappa(comp, ln_rho, ln_t)
    }
}

impl Opacity for Freedman08 {
    fn id(&self) -> &'static str {
        "freedman08"
    }

    /// Bicubic table value, shifted in Z as [`FreedmanZScaling`] says; `frac_lowt` = 1.
    fn kappa(&self, comp: &Composition, ln_rho: f64, ln_t: f64) -> Result<KapState, KapError> {
        check_input(self.id(), comp, ln_rho, ln_t)?;
        let met = self.met(comp.z)?;
        let (u, v) = log10_r_t(ln_rho, ln_t);
        let lk = self
            .eval_log(met, u, v)
            .ok_or_else(|| self.domain_error(self.id(), u, v))?;
        check_output(self.id(), lk.to_state(1.0), ln_rho, ln_t)
    }
}
