//! `mesa_r7623`: the opacity combination MESA r7623 gave Chen & Rogers (2016): the low-T
//! Freedman tables below, OPAL GS98 Type 1 above, blended in log T (docs/physics-params.md §5b,
//! from an r7xxx `kap/private/kap_eval.f`), plus documented extensions where neither table
//! reaches.
//!
//! In the tables' variables u = log10 R (R = ρ/T6³), v = log10 T:
//!
//! 1. **Blend (MESA).** κ = (1 − α) κ_low + α κ_high, linear in κ as MESA does, with α = 0 for
//!    v ≤ v_lo and 1 for v ≥ v_hi, v_lo = 3.80, v_hi = 3.88 (MESA's `kap_blend_logT_lower_bdy` /
//!    `upper_bdy` defaults of that era; the older pair was 4.0 / 4.1; which pair r7623 itself
//!    used is unconfirmed, 3.80 / 3.88 being the more likely, docs/physics-params.md §5b).
//!    *Deviation:* MESA's α is linear in v, which makes ∂κ/∂T jump at v_lo and v_hi; here
//!    α = s²(3 − 2s), s = (v − v_lo)/(v_hi − v_lo), the C¹ smoothstep with the same end points
//!    and the same value at the midpoint (|α − s| ≤ 0.096), so the Newton solver sees continuous
//!    derivatives. [`BlendShape::Linear`] gives MESA's α.
//! 2. **Low side** κ_low: the Freedman table ([`Freedman08`], Z-scaled as
//!    [`FreedmanZScaling`] says) for u ≤ 9. Beyond its high-R edge (u > 9, i.e.
//!    ρ > 10⁹ T6³ g cm⁻³: ρ > 1 g cm⁻³ at 1000 K, > 0.03 g cm⁻³ at 300 K) the table is continued
//!    by κ ∝ ρ at fixed T (collision-induced H₂ absorption, which the table itself follows at
//!    high R and low T): log10 κ = log10 κ_table(9, v) + (u − 9), reached by a C¹ smoothstep in
//!    log10 κ over u = 8.5…9.
//! 3. **High side** κ_high: the OPAL GS98 tables ([`OpalGs98`], interpolated in X, Z) for
//!    u ≤ 1. Beyond OPAL's high-R edge — the dense, deep convective envelope of a sub-Neptune
//!    (log T ≈ 3.9–4.5, log ρ ≈ −2…1, u ≈ 2…7), where neither table has data (the Freedman
//!    table's entries there only repeat its T = 4000 K values) — the opacity is continued by
//!    the Kramers law κ ∝ ρ T^−3.5 at fixed T, i.e. log10 κ = log10 κ_OPAL(1, v) + (u − 1),
//!    reached by a C¹ smoothstep in log10 κ over u = 0.5…1. Bound–free and free–free absorption
//!    by partly ionised hydrogen grow like ρ there; the value only has to be right enough to
//!    decide that the zone is convective (∇_rad ≫ ∇_ad). At log T = 4, log ρ = −1 it gives
//!    κ ≈ 2.6×10⁶ cm² g⁻¹: ∼25× below the Kramers free–free value for fully ionised gas,
//!    3.7×10²² (X+Y)(1+X) ρ T^−3.5 ≈ 6×10⁷ cm² g⁻¹ (the textbook law, e.g. Kippenhahn, Weigert
//!    & Weiss 2012, §17; coefficient as commonly quoted, not checked against the text), and
//!    6×10⁵ times the frozen Freedman-table entry (4.3 cm² g⁻¹) that MESA's table holds there.
//! 4. **No data, no extension:** u < −8 (ρ < 10⁻⁸ T6³), v < 1.88 (T < 76 K), v > 8.70, or an
//!    OPAL cell with a missing entry (u near 1 at v ≥ 7.2): `KapError::OutOfDomain` naming the
//!    table.
//!
//! The composition must lie within the OPAL tables (X ∈ [0.70, 0.80], Z ∈ [0.02, 0.04]) at
//! every T (`InvalidInput` otherwise); the Freedman table has no X dependence.
//!
//! `frac_lowt` = (1 − α)(1 − w₉): the weight of the Freedman table itself, w₉ being the weight of
//! its u > 9 continuation.

use crate::freedman08::{Freedman08, FreedmanZScaling};
use crate::opal_gs98::OpalGs98;
use crate::{check_input, check_output, log10_r_t, smoothstep, LogKap};
use kelvin_api::{Composition, KapError, KapState, Opacity};
use serde::{Deserialize, Serialize};
use std::f64::consts::LN_10;

/// MESA's default lower log10 T of the low-T/OPAL blend (`kap_blend_logT_lower_bdy`,
/// docs/physics-params.md §5b).
pub const BLEND_LOG10_T_LOWER: f64 = 3.80;
/// MESA's default upper log10 T of the blend (`kap_blend_logT_upper_bdy`).
pub const BLEND_LOG10_T_UPPER: f64 = 3.88;
/// The "old value" pair in MESA's comment, lower bound.
pub const BLEND_LOG10_T_LOWER_OLD: f64 = 4.0;
/// The "old value" pair in MESA's comment, upper bound.
pub const BLEND_LOG10_T_UPPER_OLD: f64 = 4.1;

/// OPAL's highest log10 R (the anchor of the high-R continuation).
pub const OPAL_EDGE_LOG10_R: f64 = 1.0;
/// Where the blend from OPAL into its high-R continuation starts [log10 R].
pub const OPAL_EXT_START_LOG10_R: f64 = 0.5;
/// The Freedman table's highest log10 R (the anchor of its continuation).
pub const LOWT_EDGE_LOG10_R: f64 = 9.0;
/// Where the blend from the Freedman table into its continuation starts [log10 R].
pub const LOWT_EXT_START_LOG10_R: f64 = 8.5;
/// ∂ log10 κ / ∂ log10 ρ at constant T of both continuations: κ ∝ ρ (Kramers bound–free /
/// free–free, κ ∝ ρ T^−3.5, e.g. Kippenhahn, Weigert & Weiss 2012, §17; and H₂
/// collision-induced absorption at low T).
pub const EXT_D_LOG10_KAPPA_D_LOG10_R: f64 = 1.0;

/// The shape of the blend weight α(log T).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BlendShape {
    /// C¹ smoothstep α = s²(3 − 2s) (default; continuous ∂κ/∂T).
    #[default]
    Smoothstep,
    /// MESA's linear α = s (∂κ/∂T jumps at both ends of the blend).
    Linear,
}

/// Options of [`Cr16Opacity`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Cr16Options {
    /// Lower log10 T \[K\] of the Freedman → OPAL blend; MESA r7623 default 3.80.
    /// Allowed: 3.75 (OPAL's lowest T) ≤ lower < upper.
    pub blend_log10_t_lower: f64,
    /// Upper log10 T \[K\] of the blend; MESA r7623 default 3.88. Allowed: ≤ 4.50 (the
    /// Freedman table's highest T).
    pub blend_log10_t_upper: f64,
    /// Shape of the blend weight; default smoothstep (see the module docs).
    pub blend_shape: BlendShape,
    /// Metallicity scaling of the Freedman table; default Freedman (2014) eq. (5) term with
    /// MESA r7623's Z labels.
    pub z_scaling: FreedmanZScaling,
    /// Composition for which the OPAL tables are combined once at construction (speed only;
    /// other compositions are interpolated per call). Default CR16's X = 0.72, Z = 0.03.
    pub cache_composition: Option<Composition>,
}

impl Default for Cr16Options {
    fn default() -> Self {
        Self {
            blend_log10_t_lower: BLEND_LOG10_T_LOWER,
            blend_log10_t_upper: BLEND_LOG10_T_UPPER,
            blend_shape: BlendShape::Smoothstep,
            z_scaling: FreedmanZScaling::Freedman14MesaLabels,
            cache_composition: Some(Composition::cr16()),
        }
    }
}

/// The MESA r7623 opacity of CR16 (id `mesa_r7623`); see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct Cr16Opacity {
    lowt: Freedman08,
    opal: OpalGs98,
    opts: Cr16Options,
    /// (X, Z, [M/H]) of the cache composition, checked against the OPAL range at construction.
    cached: Option<(f64, f64, f64)>,
}

const ID: &str = "mesa_r7623";

impl Cr16Opacity {
    /// Builds the combination from the embedded tables; `InvalidInput` for blend bounds outside
    /// 3.75 ≤ lower < upper ≤ 4.50 or a cache composition outside the OPAL tables.
    pub fn new(opts: Cr16Options) -> Result<Self, KapError> {
        let (lo, hi) = (opts.blend_log10_t_lower, opts.blend_log10_t_upper);
        if !(lo.is_finite() && lo >= 3.75) {
            return Err(KapError::InvalidInput {
                kap: ID,
                what: "blend_log10_t_lower (must be >= 3.75, OPAL's lowest log T)",
                value: lo,
            });
        }
        if !(hi.is_finite() && hi > lo && hi <= 4.5) {
            return Err(KapError::InvalidInput {
                kap: ID,
                what: "blend_log10_t_upper (must be > lower and <= 4.50, the Freedman table's highest log T)",
                value: hi,
            });
        }
        let lowt = Freedman08::new(opts.z_scaling)?;
        let (opal, cached) = match opts.cache_composition {
            Some(c) => (
                OpalGs98::with_cache(c.x, c.z)?,
                Some((c.x, c.z, lowt.met(c.z)?)),
            ),
            None => (OpalGs98::new()?, None),
        };
        Ok(Self {
            lowt,
            opal,
            opts,
            cached,
        })
    }

    /// The options in use.
    pub fn options(&self) -> &Cr16Options {
        &self.opts
    }

    /// The low-T component.
    pub fn freedman08(&self) -> &Freedman08 {
        &self.lowt
    }

    /// The high-T component.
    pub fn opal_gs98(&self) -> &OpalGs98 {
        &self.opal
    }

    /// κ at linear ρ [g cm⁻³] and T \[K\] (rejects ρ ≤ 0, T ≤ 0).
    pub fn kappa_rho_t(&self, comp: &Composition, rho: f64, t: f64) -> Result<KapState, KapError> {
        let (ln_rho, ln_t) = crate::ln_of_rho_t(ID, rho, t)?;
        self.kappa(comp, ln_rho, ln_t)
    }

    /// The blend weight α(v) of OPAL and dα/dv.
    #[inline]
    fn alpha(&self, v: f64) -> (f64, f64) {
        let (lo, hi) = (self.opts.blend_log10_t_lower, self.opts.blend_log10_t_upper);
        match self.opts.blend_shape {
            BlendShape::Smoothstep => smoothstep(v, lo, hi),
            BlendShape::Linear => {
                if v <= lo {
                    (0.0, 0.0)
                } else if v >= hi {
                    (1.0, 0.0)
                } else {
                    ((v - lo) / (hi - lo), 1.0 / (hi - lo))
                }
            }
        }
    }

    /// Low side: Freedman table with its u > 9 continuation; returns (value, w₉).
    #[inline]
    fn low_side(&self, met: f64, u: f64, v: f64) -> Result<(LogKap, f64), KapError> {
        let err = || self.lowt.domain_error(ID, u, v);
        let (w, dw) = smoothstep(u, LOWT_EXT_START_LOG10_R, LOWT_EDGE_LOG10_R);
        if w == 0.0 {
            return Ok((self.lowt.eval_log(met, u, v).ok_or_else(err)?, 0.0));
        }
        let edge = self
            .lowt
            .eval_log(met, LOWT_EDGE_LOG10_R, v)
            .ok_or_else(err)?;
        let ext = continue_in_r(edge, LOWT_EDGE_LOG10_R, u);
        if w == 1.0 {
            return Ok((ext, 1.0));
        }
        let tab = self.lowt.eval_log(met, u, v).ok_or_else(err)?;
        Ok((LogKap::blend_log(tab, ext, w, dw, 0.0), w))
    }

    /// High side: OPAL with its u > 1 continuation.
    #[inline]
    fn high_side(&self, comp: &Composition, u: f64, v: f64) -> Result<LogKap, KapError> {
        let err = || OpalGs98::domain_error(ID, u, v);
        let (w, dw) = smoothstep(u, OPAL_EXT_START_LOG10_R, OPAL_EDGE_LOG10_R);
        if w == 0.0 {
            return self.opal.eval_log(comp, u, v)?.ok_or_else(err);
        }
        let edge = self
            .opal
            .eval_log(comp, OPAL_EDGE_LOG10_R, v)?
            .ok_or_else(err)?;
        let ext = continue_in_r(edge, OPAL_EDGE_LOG10_R, u);
        if w == 1.0 {
            return Ok(ext);
        }
        let tab = self.opal.eval_log(comp, u, v)?.ok_or_else(err)?;
        Ok(LogKap::blend_log(tab, ext, w, dw, 0.0))
    }
}

/// log10 κ(u, v) = log10 κ(u_edge, v) + s (u − u_edge), s = [`EXT_D_LOG10_KAPPA_D_LOG10_R`].
#[inline]
fn continue_in_r(edge: LogKap, u_edge: f64, u: f64) -> LogKap {
    LogKap {
        f: edge.f + EXT_D_LOG10_KAPPA_D_LOG10_R * (u - u_edge),
        f_u: EXT_D_LOG10_KAPPA_D_LOG10_R,
        f_v: edge.f_v,
    }
}

impl Opacity for Cr16Opacity {
    fn id(&self) -> &'static str {
        ID
    }

    fn kappa(&self, comp: &Composition, ln_rho: f64, ln_t: f64) -> Result<KapState, KapError> {
        check_input(ID, comp, ln_rho, ln_t)?;
        // The OPAL composition range is enforced at every T, so that a composition the
        // combination cannot serve is rejected at the first call, not when the model heats up.
        let met = match self.cached {
            Some((x, z, met)) if x == comp.x && z == comp.z => met,
            _ => {
                OpalGs98::check_composition(comp)?;
                self.lowt.met(comp.z)?
            }
        };
        let (u, v) = log10_r_t(ln_rho, ln_t);
        let (alpha, d_alpha) = self.alpha(v);
        let s = if alpha == 0.0 {
            let (lo, w9) = self.low_side(met, u, v)?;
            lo.to_state(1.0 - w9)
        } else if alpha == 1.0 {
            self.high_side(comp, u, v)?.to_state(0.0)
        } else {
            let (lo, w9) = self.low_side(met, u, v)?;
            let hi = self.high_side(comp, u, v)?;
            // κ = (1 − α) κ_lo + α κ_hi, linear in κ (MESA); partials of log10 κ.
            let m = lo.f.max(hi.f);
            let (k_lo, k_hi) = (10f64.powf(lo.f - m), 10f64.powf(hi.f - m));
            let (a_lo, a_hi) = ((1.0 - alpha) * k_lo, alpha * k_hi);
            let k = a_lo + a_hi;
            let blended = LogKap {
                f: m + k.log10(),
                f_u: (a_lo * lo.f_u + a_hi * hi.f_u) / k,
                f_v: (a_lo * lo.f_v + a_hi * hi.f_v + d_alpha * (k_hi - k_lo) / LN_10) / k,
            };
            blended.to_state((1.0 - alpha) * (1.0 - w9))
        };
        check_output(ID, s, ln_rho, ln_t)
    }
}
