//! Hydrogen's plasma phase transition (SCvH95 README §3): the treatment chosen, the
//! transition pressure from `RHO_CRIT`, and which hydrogen table a point uses.

use super::Scvh95;

/// Treatment of hydrogen's plasma phase transition (SCvH95 README §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PptTreatment {
    /// Phase-1/phase-2 tables on either side of the transition pressure, as the SCvH README
    /// §3 describes for applications that want the first-order transition.
    PhaseTables,
    /// `H_TAB_I` everywhere, smooth across the PPT region (the default: MESA's choice, and C¹).
    Smoothed,
}

/// Which hydrogen table a point uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HydrogenTable {
    /// `H_TAB_I.A`.
    Interpolated,
    /// `H_TAB_P1.A` (low-density phase).
    Phase1,
    /// `H_TAB_P2.A` (high-density phase).
    Phase2,
}

impl Scvh95 {
    /// The PPT transition pressure log10 P at log10 T (README §3): 11.75 at and above the
    /// critical log T = 4.18, linear interpolation in `RHO_CRIT` below; `None` outside
    /// 3.54 ≤ log T < 4.82.
    pub fn ppt_transition_log10_p(&self, log10_t: f64) -> Option<f64> {
        let c = &self.tables.coexistence;
        if !(3.54..4.82).contains(&log10_t) {
            return None;
        }
        if log10_t >= 4.18 {
            return Some(11.75);
        }
        let k = c.windows(2).position(|w| log10_t <= w[1].log10_t)?;
        let (a, b) = (c[k], c[k + 1]);
        let f = (log10_t - a.log10_t) / (b.log10_t - a.log10_t);
        Some(a.log10_p + f * (b.log10_p - a.log10_p))
    }

    /// Which hydrogen table (log10 T, log10 P) uses under the current options.
    pub fn hydrogen_table(&self, log10_t: f64, log10_p: f64) -> HydrogenTable {
        if self.opts.ppt == PptTreatment::PhaseTables && log10_p > 10.5 && log10_p < 14.1 {
            if let Some(pt) = self.ppt_transition_log10_p(log10_t) {
                return if log10_p < pt {
                    HydrogenTable::Phase1
                } else {
                    HydrogenTable::Phase2
                };
            }
        }
        HydrogenTable::Interpolated
    }
}
