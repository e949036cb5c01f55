//! The state of the mixture at (ln P, ln T): the domain checks, the species from the tables
//! and the ideal gas, their mixture, the response functions and the physical checks.

use super::blend::table_weight;
use super::data::{HE_NAME, H_I_NAME};
use super::fields::View;
use super::grid::Sample;
use super::mixture::{dpt, mix, Component, Sp};
use super::{
    low_t_extension_max_log10_p, HydrogenTable, MetalTreatment, Scvh95,
    COLD_DENSE_EXTENSION_ISOTHERMS, COLD_DENSE_MIN_LOG10_P, ID, IONISATION_MAX, LOG10_P_IDEAL_MAX,
    LOG10_T_MAX, LOG10_T_MIN, LOG10_T_TABLE_MIN,
};
use crate::ideal;
use kelvin_api::constants::{M_HELIUM_CGS, M_HYDROGEN_CGS, M_U_CGS};
use kelvin_api::{Composition, EosError, EosState};
use std::f64::consts::LN_10;

/// Where a state is evaluated, and how the composition is split between the species.
#[derive(Debug, Clone, Copy)]
struct Point {
    ln_p: f64,
    ln_t: f64,
    log_p: f64,
    log_t: f64,
    /// Helium as the tables see it: Y + Z with [`MetalTreatment::AsHelium`], else Y.
    y_he: f64,
    /// Metals as a component of their own (0 with [`MetalTreatment::AsHelium`]).
    z_sep: f64,
}

/// Hydrogen and helium as the tables give them, and the share of SCvH data (not the low-T
/// or cold dense extension) in them.
struct TableSpecies {
    h: Sp,
    he: Sp,
    share: f64,
}

impl Scvh95 {
    /// The H/He(/Z) state at (ln P, ln T).
    pub(super) fn state(
        &self,
        comp: &Composition,
        ln_p: f64,
        ln_t: f64,
    ) -> Result<EosState, EosError> {
        check_composition(comp)?;
        let pt = self.point(comp, ln_p, ln_t);
        self.check_temperature(&pt)?;
        let w = table_weight(pt.log_p, pt.log_t);
        let use_table = w.v > 0.0;
        let use_ideal = w.v < 1.0;
        if use_ideal {
            self.check_ideal_domain(&pt)?;
        }
        let need_h = comp.x > 0.0;
        let need_he = pt.y_he > 0.0;
        let TableSpecies {
            mut h,
            mut he,
            share,
        } = if use_table {
            self.table_species(&pt, need_h, need_he)?
        } else {
            TableSpecies {
                h: Sp::default(),
                he: Sp::default(),
                share: 1.0,
            }
        };
        if use_ideal {
            let with_ideal = |tab: &Sp, ide: Sp| {
                if use_table {
                    Sp::blend(tab, &ide, &w)
                } else {
                    ide
                }
            };
            if need_h {
                let hi = Sp::from_ideal(&ideal::hydrogen(ln_p, ln_t), self.tables.s_offset_h);
                h = with_ideal(&h, hi);
            }
            if need_he {
                let hei = Sp::from_ideal(&ideal::helium(ln_p, ln_t), self.tables.s_offset_he);
                he = with_ideal(&he, hei);
            }
        }
        let (m, particles) =
            self.mix_species(comp.x, &pt, need_h.then_some(&h), need_he.then_some(&he));
        let st = finish(&m, particles, ln_p, ln_t, w.v * share);
        validate(&st)
            .map_err(|what| self.point_error(&pt, format!("non-physical result: {what}")))?;
        Ok(st)
    }

    /// The point (ln P, ln T) with the composition split as the metal treatment asks.
    fn point(&self, comp: &Composition, ln_p: f64, ln_t: f64) -> Point {
        let log_p = ln_p / LN_10;
        let log_t = ln_t / LN_10;
        let (y_he, z_sep) = match self.opts.metals {
            MetalTreatment::AsHelium => (comp.y + comp.z, 0.0),
            MetalTreatment::AdditiveVolume { .. } => (comp.y, comp.z),
        };
        Point {
            ln_p,
            ln_t,
            log_p,
            log_t,
            y_he,
            z_sep,
        }
    }

    /// [`EosError::OutOfDomain`] at the point.
    fn point_error(&self, pt: &Point, reason: String) -> EosError {
        self.out_of_domain(pt.log_p, pt.log_t, pt.y_he, reason)
    }

    /// log T within [[`LOG10_T_MIN`], [`LOG10_T_MAX`]].
    fn check_temperature(&self, pt: &Point) -> Result<(), EosError> {
        if !(LOG10_T_MIN..=LOG10_T_MAX).contains(&pt.log_t) {
            return Err(
                self.point_error(pt, format!("log T outside [{LOG10_T_MIN}, {LOG10_T_MAX}]"))
            );
        }
        Ok(())
    }

    /// Where the ideal gas contributes: log P ≤ [`LOG10_P_IDEAL_MAX`] and the Saha hydrogen
    /// ionisation estimate ≤ [`IONISATION_MAX`].
    fn check_ideal_domain(&self, pt: &Point) -> Result<(), EosError> {
        if pt.log_p > LOG10_P_IDEAL_MAX {
            return Err(self.point_error(
                pt,
                format!(
                    "log P > {LOG10_P_IDEAL_MAX} outside the tables, where the ideal-gas \
                     extension is not valid"
                ),
            ));
        }
        let x_e = ideal::h_ionisation_estimate(pt.ln_p, pt.ln_t);
        if x_e > IONISATION_MAX {
            return Err(self.point_error(
                pt,
                format!(
                    "below the tables' pressure range and hot: Saha H ionisation {x_e:.2e} > \
                     {IONISATION_MAX:e}, and the ideal-gas extension has no ions"
                ),
            ));
        }
        Ok(())
    }

    /// The point is outside table `name`, with the edge it crossed.
    fn outside_table(&self, pt: &Point, name: &str) -> EosError {
        let edge = if pt.log_t < LOG10_T_TABLE_MIN {
            format!(
                "below the tables' lowest isotherm (log T {LOG10_T_TABLE_MIN}) the ideal-gas \
                 extension reaches only log P ≤ {:.2} here",
                low_t_extension_max_log10_p(pt.log_t)
            )
        } else if pt.log_p > COLD_DENSE_MIN_LOG10_P {
            format!(
                "above log P {COLD_DENSE_MIN_LOG10_P} the cold dense extension reaches only \
                 {COLD_DENSE_EXTENSION_ISOTHERMS} isotherms (0.08 dex) below the coolest \
                 tabulated one"
            )
        } else {
            "above the isotherm's maximum pressure, or outside its range".to_string()
        };
        self.point_error(pt, format!("outside table {name} ({edge})"))
    }

    /// Hydrogen (from the table [`Scvh95::hydrogen_table`] names) and helium from the
    /// tables, where they are needed.
    fn table_species(
        &self,
        pt: &Point,
        need_h: bool,
        need_he: bool,
    ) -> Result<TableSpecies, EosError> {
        let (log_t, log_p) = (pt.log_t, pt.log_p);
        let mut h = Sp::default();
        let mut he = Sp::default();
        let mut share: f64 = 1.0;
        let h_table = if need_h {
            self.hydrogen_table(log_t, log_p)
        } else {
            HydrogenTable::Interpolated
        };
        let mut q = Sample::default();
        let mut mask = 0;
        if need_he || h_table == HydrogenTable::Interpolated {
            mask = self
                .tables
                .h_he
                .grid
                .eval(log_t, log_p, &mut q)
                .unwrap_or(0);
        }
        if need_h {
            let single = match h_table {
                HydrogenTable::Interpolated => None,
                HydrogenTable::Phase1 => Some(self.tables.phase_table(1)?),
                HydrogenTable::Phase2 => Some(self.tables.phase_table(2)?),
            };
            h = match single {
                None if mask & 1 != 0 => {
                    let v = View { q: &q, s: 0 };
                    share = share.min(v.table_share());
                    Sp::from_table(v)
                }
                None => return Err(self.outside_table(pt, H_I_NAME)),
                Some(t) => {
                    let qh = t
                        .sample(log_t, log_p)
                        .ok_or_else(|| self.outside_table(pt, t.name))?;
                    let v = View { q: &qh, s: 0 };
                    share = share.min(v.table_share());
                    Sp::from_table(v)
                }
            };
        }
        if need_he {
            if mask & 2 == 0 {
                return Err(self.outside_table(pt, HE_NAME));
            }
            let v = View { q: &q, s: 1 };
            if mask & 1 != 0 {
                share = share.min(v.table_share());
            }
            he = Sp::from_table(v);
        }
        Ok(TableSpecies { h, he, share })
    }

    /// The mixture of hydrogen (mass fraction `x`), helium and, with
    /// [`MetalTreatment::AdditiveVolume`], the metals as a third component: its state and
    /// particles per gram.
    fn mix_species(&self, x: f64, pt: &Point, h: Option<&Sp>, he: Option<&Sp>) -> (Sp, f64) {
        let z_state;
        let first = Sp::default();
        let mut comps = [Component {
            mass_frac: 0.0,
            m_nucleus: 1.0,
            sp: &first,
        }; 3];
        let mut nc = 0;
        if let Some(h) = h {
            comps[nc] = Component {
                mass_frac: x,
                m_nucleus: M_HYDROGEN_CGS,
                sp: h,
            };
            nc += 1;
        }
        if let Some(he) = he {
            comps[nc] = Component {
                mass_frac: pt.y_he,
                m_nucleus: M_HELIUM_CGS,
                sp: he,
            };
            nc += 1;
        }
        if let MetalTreatment::AdditiveVolume { mu_z, rho0_cgs } = self.opts.metals {
            if pt.z_sep > 0.0 {
                z_state = Sp::from_ideal(&ideal::noble_abel(pt.ln_p, pt.ln_t, mu_z, rho0_cgs), 0.0);
                comps[nc] = Component {
                    mass_frac: pt.z_sep,
                    m_nucleus: mu_z * M_U_CGS,
                    sp: &z_state,
                };
                nc += 1;
            }
        }
        mix(&comps[..nc])
    }
}

/// Mass fractions must be finite, non-negative and sum to 1 (to 1e-6).
fn check_composition(c: &Composition) -> Result<(), EosError> {
    let bad = |reason: String| EosError::Composition {
        eos: ID,
        x: c.x,
        y: c.y,
        z: c.z,
        reason,
    };
    for v in [c.x, c.y, c.z] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(bad("mass fractions must be finite and non-negative".into()));
        }
    }
    let sum = c.x + c.y + c.z;
    if (sum - 1.0).abs() > 1e-6 {
        return Err(bad(format!("X + Y + Z = {sum} ≠ 1")));
    }
    Ok(())
}

/// Response functions from the mixture's derivatives (module docs give the relations).
fn finish(m: &Sp, particles_per_gram: f64, ln_p: f64, ln_t: f64, frac_table: f64) -> EosState {
    let chi_rho = 1.0 / m.ln_rho_p_r;
    let chi_t = -m.ln_rho_t_r * chi_rho;
    let (sp, st) = (m.s_p_r, m.s_t_r);
    let inv_st = 1.0 / st.val;
    let grad = -sp.val * inv_st;
    let inv_st2 = inv_st * inv_st;
    let grad_ad = dpt(
        grad,
        -(sp.d_ln_p * st.val - sp.val * st.d_ln_p) * inv_st2,
        -(sp.d_ln_t * st.val - sp.val * st.d_ln_t) * inv_st2,
    );
    let cp = st.val;
    let p_over_rho_t = (ln_p - m.ln_rho.val - ln_t).exp();
    let cv = cp - p_over_rho_t * chi_t * chi_t * m.ln_rho_p_r;
    let gamma1 = chi_rho / (1.0 - chi_t * grad);
    EosState {
        ln_p,
        ln_t,
        ln_rho: m.ln_rho,
        s: m.s,
        u: m.u,
        grad_ad,
        chi_rho,
        chi_t,
        cp,
        cv,
        gamma1,
        mu: 1.0 / (particles_per_gram * M_U_CGS),
        frac_table,
    }
}

/// What makes a mixed state non-physical (the first failed check of [`validate`]).
#[derive(Debug, thiserror::Error)]
pub(crate) enum Unphysical {
    /// A value or partial derivative is NaN or infinite.
    #[error("a non-finite value")]
    NonFinite,
    /// Not c_p > c_v > 0.
    #[error("c_p = {cp:e}, c_v = {cv:e}")]
    HeatCapacities {
        /// c_p [erg g⁻¹ K⁻¹].
        cp: f64,
        /// c_v [erg g⁻¹ K⁻¹].
        cv: f64,
    },
    /// Not 0 < ∇_ad < 1.
    #[error("grad_ad = {0}")]
    GradAd(f64),
    /// Not χ_ρ > 0.
    #[error("chi_rho = {0}")]
    ChiRho(f64),
}

/// Finite values; c_p > c_v > 0; 0 < ∇_ad < 1; χ_ρ > 0.
pub(crate) fn validate(s: &EosState) -> Result<(), Unphysical> {
    let all = [
        s.ln_rho.val,
        s.ln_rho.d_ln_p,
        s.ln_rho.d_ln_t,
        s.s.val,
        s.s.d_ln_p,
        s.s.d_ln_t,
        s.u.val,
        s.u.d_ln_p,
        s.u.d_ln_t,
        s.grad_ad.val,
        s.grad_ad.d_ln_p,
        s.grad_ad.d_ln_t,
        s.chi_rho,
        s.chi_t,
        s.cp,
        s.cv,
        s.gamma1,
        s.mu,
    ];
    if all.iter().any(|v| !v.is_finite()) {
        return Err(Unphysical::NonFinite);
    }
    if !(s.cp > s.cv && s.cv > 0.0) {
        return Err(Unphysical::HeatCapacities { cp: s.cp, cv: s.cv });
    }
    if !(s.grad_ad.val > 0.0 && s.grad_ad.val < 1.0) {
        return Err(Unphysical::GradAd(s.grad_ad.val));
    }
    if s.chi_rho <= 0.0 {
        return Err(Unphysical::ChiRho(s.chi_rho));
    }
    Ok(())
}
