//! The state at a point: the additive-volume mixture of the pure tables (or the nearest
//! CD21 table), ∇_ad and its partials, and the derived quantities.

use super::grid::{Cms19Point, Miss};
use super::{Cms19, Cms19Table, CD21_Y_TOLERANCE, GRAD_AD_FD_STEP};
use kelvin_api::constants::{K_BOLTZMANN_CGS, M_HELIUM_CGS, M_HYDROGEN_CGS, M_U_CGS};
use kelvin_api::{Composition, Dpt, EosError, EosState};

/// Ideal entropy of mixing of an H/He mixture with helium mass fraction `y` \[erg g⁻¹ K⁻¹\].
///
/// $$ s_{\rm mix} = -\frac{k_B}{m_u}\left(n_{\rm H}\ln x_{\rm H} + n_{\rm He}\ln x_{\rm He}\right),
/// \quad x_i = \frac{n_i}{n_{\rm H}+n_{\rm He}},\ n_{\rm H} = \frac{X}{A_{\rm H}},\
/// n_{\rm He} = \frac{Y}{A_{\rm He}}, $$
///
/// with X = 1 − Y and A the atomic masses: the ideal mixing entropy of the two nuclear species,
/// independent of P and T, as in the additive-volume mixture of Chabrier, Mazevet & Soubiran
/// (2019), ApJ 872, 51, Eqs. (8)–(11) (the equation range README_DirEOS2021 cites for the
/// mixing procedure). This form (rather than the electron- and molecule-counting form of
/// Saumon, Chabrier & van Horn 1995, §5) is what the published CD21 Y = 0.275 table contains
/// wherever H–He interactions vanish: s_CD21 − (X s_H + Y s_He) = 0.2332 k_B/m_u there, this
/// formula's value (checked by `tests/cms19_tables.rs`). Zero for y = 0 or 1.
pub fn mixing_entropy(y: f64) -> f64 {
    let x = 1.0 - y;
    let n_h = x * M_U_CGS / M_HYDROGEN_CGS;
    let n_he = y * M_U_CGS / M_HELIUM_CGS;
    let n = n_h + n_he;
    let term = |ni: f64| if ni > 0.0 { -ni * (ni / n).ln() } else { 0.0 };
    (term(n_h) + term(n_he)) * K_BOLTZMANN_CGS / M_U_CGS
}

/// A mixture's interpolated fields before the derived quantities.
struct Mix {
    ln_rho: Dpt,
    s: Dpt,
    u: Dpt,
}

/// Additive-volume mixture of table points with mass fractions `w_i` (Σ w_i = 1), plus a
/// constant mixing entropy: 1/ρ = Σ w_i/ρ_i, s = Σ w_i s_i + s_mix, u = Σ w_i u_i
/// (Chabrier, Mazevet & Soubiran 2019, ApJ 872, 51, Eqs. 8–11). With φ_i = (w_i/ρ_i)ρ the
/// volume fractions, ∂ln ρ = Σ φ_i ∂ln ρ_i.
fn additive_volume(parts: &[(f64, Cms19Point)], s_mix: f64) -> Mix {
    let v: f64 = parts.iter().map(|(w, p)| w * (-p.ln_rho.val).exp()).sum();
    let mut ln_rho = Dpt::constant(-v.ln());
    let mut s = Dpt::constant(s_mix);
    let mut u = Dpt::constant(0.0);
    let add = |acc: &mut Dpt, c: f64, q: Dpt| {
        acc.val += c * q.val;
        acc.d_ln_p += c * q.d_ln_p;
        acc.d_ln_t += c * q.d_ln_t;
    };
    for (w, p) in parts {
        let phi = w * (-p.ln_rho.val).exp() / v;
        ln_rho.d_ln_p += phi * p.ln_rho.d_ln_p;
        ln_rho.d_ln_t += phi * p.ln_rho.d_ln_t;
        add(&mut s, *w, p.s);
        add(&mut u, *w, p.u);
    }
    Mix { ln_rho, s, u }
}

impl Cms19 {
    /// The effective helium fraction of `comp` (Y + Z when metals count as helium).
    pub(super) fn helium_fraction_of(&self, comp: &Composition) -> Result<f64, EosError> {
        let bad = |reason: String| EosError::Composition {
            eos: self.table.id(),
            x: comp.x,
            y: comp.y,
            z: comp.z,
            reason,
        };
        for v in [comp.x, comp.y, comp.z] {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(bad("mass fractions must be finite and in [0, 1]".into()));
            }
        }
        if comp.z > 0.0 && !self.opts.metals_as_helium {
            return Err(bad(
                "Z > 0 with metals_as_helium = false: the tables hold only H and He".into(),
            ));
        }
        let y = if self.opts.metals_as_helium {
            comp.y + comp.z
        } else {
            comp.y
        };
        if y > 1.0 + 1e-12 {
            return Err(bad(format!("Y_eff = {y} exceeds 1")));
        }
        Ok(y.min(1.0))
    }

    fn domain_err(&self, miss: Miss, k: usize, ln_p: f64, ln_t: f64, y: f64) -> EosError {
        let name = self.table.files()[k].file_name();
        let grid = &self.grids[k];
        let reason = match miss {
            Miss::TRange => {
                let (lo, hi) = grid.log10_t_range();
                format!("log10 T outside the range [{lo:.2}, {hi:.2}] of {name}")
            }
            Miss::PRange => {
                let (lo, hi) = grid.log10_p_gpa_range();
                format!(
                    "log10 P outside the range [{lo:.2}, {hi:.2}] GPa (= [{:.2}, {:.2}] in cgs) \
                     of {name}",
                    lo + 10.0,
                    hi + 10.0
                )
            }
            Miss::Masked => format!(
                "the table cell touches a missing or unphysical entry of {name} (masked: \
                 non-finite, log10 rho < -8, chi_rho <= 0 or c_p <= 0)"
            ),
        };
        EosError::OutOfDomain {
            eos: self.table.id(),
            log10_p: ln_p / std::f64::consts::LN_10,
            log10_t: ln_t / std::f64::consts::LN_10,
            y,
            reason,
        }
    }

    /// The state at (ln P \[dyn cm⁻²\], ln T \[K\]) for an effective helium fraction `y`
    /// (metals already folded in): the additive-volume mixture for `"cms19"`, the nearest
    /// table (|Y − Y_table| ≤ [`CD21_Y_TOLERANCE`]) for `"cd21"`.
    pub fn eval_pt_y(&self, y: f64, ln_p: f64, ln_t: f64) -> Result<EosState, EosError> {
        let id = self.table.id();
        for (what, value) in [("ln_p", ln_p), ("ln_t", ln_t), ("y", y)] {
            if !value.is_finite() {
                return Err(EosError::InvalidInput {
                    eos: id,
                    what,
                    value,
                });
            }
        }
        if !(0.0..=1.0).contains(&y) {
            return Err(EosError::InvalidInput {
                eos: id,
                what: "y",
                value: y,
            });
        }
        // (grid index, mass fraction) of the components, and the mixing entropy.
        let (parts, s_mix): (Vec<(usize, f64)>, f64) = match self.table {
            Cms19Table::Ivl => (
                [(0usize, 1.0 - y), (1usize, y)]
                    .into_iter()
                    .filter(|(_, w)| *w > 0.0)
                    .collect(),
                mixing_entropy(y),
            ),
            Cms19Table::Cd21 => {
                let mut best: Option<(usize, f64)> = None;
                for (k, f) in self.table.files().iter().enumerate() {
                    let d = (f.helium_fraction() - y).abs();
                    best = match best {
                        Some((_, bd)) if bd <= d => best,
                        _ => Some((k, d)),
                    };
                }
                match best {
                    Some((k, d)) if d <= CD21_Y_TOLERANCE + 1e-9 => (vec![(k, 1.0)], 0.0),
                    _ => {
                        return Err(EosError::Composition {
                            eos: id,
                            x: 1.0 - y,
                            y,
                            z: 0.0,
                            reason: format!(
                                "cd21 tables exist for Y = 0.275, 0.292, 0.297 only and are \
                                 used within |dY| <= {CD21_Y_TOLERANCE} (no interpolation in Y)"
                            ),
                        })
                    }
                }
            }
        };
        let mut points = Vec::with_capacity(parts.len());
        for &(k, w) in &parts {
            let p = self.grids[k]
                .eval(ln_p, ln_t)
                .map_err(|m| self.domain_err(m, k, ln_p, ln_t, y))?;
            points.push((w, p));
        }
        let mix = additive_volume(&points, s_mix);
        let grad_ad = self.grad_ad(&parts, &mix, ln_p, ln_t, y)?;
        self.finish(mix, grad_ad, ln_p, ln_t, y)
    }

    /// ∇_ad = −(∂s/∂ln P)_T / (∂s/∂ln T)_P of the mixture at a point, or `None` outside the
    /// usable table or where c_p ≤ 0.
    fn grad_ad_value(&self, parts: &[(usize, f64)], ln_p: f64, ln_t: f64) -> Option<f64> {
        let (mut s_p, mut s_t) = (0.0, 0.0);
        for &(k, w) in parts {
            let s = self.grids[k].eval_s(ln_p, ln_t).ok()?;
            s_p += w * s.d_ln_p;
            s_t += w * s.d_ln_t;
        }
        (s_t > 0.0).then_some(-s_p / s_t)
    }

    /// ∇_ad from the mixture's entropy derivatives (the mixing entropy is constant):
    /// (∂s/∂ln P)_T dln P + (∂s/∂ln T)_P dln T = 0 ⇒ ∇_ad = −(∂s/∂ln P)_T/(∂s/∂ln T)_P.
    /// Its partials need second derivatives of the ln s interpolant, which `Grid2` does not
    /// give: they are central differences of ∇_ad with step [`GRAD_AD_FD_STEP`] (one-sided
    /// at a table edge).
    fn grad_ad(
        &self,
        parts: &[(usize, f64)],
        mix: &Mix,
        ln_p: f64,
        ln_t: f64,
        y: f64,
    ) -> Result<Dpt, EosError> {
        let fail = |reason: String| EosError::OutOfDomain {
            eos: self.table.id(),
            log10_p: ln_p / std::f64::consts::LN_10,
            log10_t: ln_t / std::f64::consts::LN_10,
            y,
            reason,
        };
        let st = mix.s.d_ln_t;
        if !(st > 0.0 && st.is_finite()) {
            return Err(fail(format!("interpolated c_p = {st} is not positive")));
        }
        let val = -mix.s.d_ln_p / st;
        let h = GRAD_AD_FD_STEP;
        let diff = |plus: Option<f64>, minus: Option<f64>| match (plus, minus) {
            (Some(a), Some(b)) => Some((a - b) / (2.0 * h)),
            (Some(a), None) => Some((a - val) / h),
            (None, Some(b)) => Some((val - b) / h),
            (None, None) => None,
        };
        let d_ln_p = diff(
            self.grad_ad_value(parts, ln_p + h, ln_t),
            self.grad_ad_value(parts, ln_p - h, ln_t),
        )
        .ok_or_else(|| fail("no neighbour in ln P to differentiate grad_ad".into()))?;
        let d_ln_t = diff(
            self.grad_ad_value(parts, ln_p, ln_t + h),
            self.grad_ad_value(parts, ln_p, ln_t - h),
        )
        .ok_or_else(|| fail("no neighbour in ln T to differentiate grad_ad".into()))?;
        Ok(Dpt {
            val,
            d_ln_p,
            d_ln_t,
        })
    }

    /// Derived quantities from the interpolated fields.
    ///
    /// χ_ρ = 1/(∂ln ρ/∂ln P)_T, χ_T = −(∂ln ρ/∂ln T)_P/(∂ln ρ/∂ln P)_T; c_p = (∂s/∂ln T)_P;
    /// Γ₁ = χ_ρ/(1 − χ_T ∇_ad); c_v = c_p χ_ρ/Γ₁ (Cox & Giuli 1968, §9.14–9.15).
    /// μ = ρ k_B T/(P m_u) is the *ideal-gas estimate* (the tables give no particle numbers):
    /// exact for an ideal gas, meaningless once the gas is dense or degenerate.
    fn finish(
        &self,
        m: Mix,
        grad_ad: Dpt,
        ln_p: f64,
        ln_t: f64,
        y: f64,
    ) -> Result<EosState, EosError> {
        let fail = |reason: String| EosError::OutOfDomain {
            eos: self.table.id(),
            log10_p: ln_p / std::f64::consts::LN_10,
            log10_t: ln_t / std::f64::consts::LN_10,
            y,
            reason,
        };
        let dp = m.ln_rho.d_ln_p;
        if !(dp > 0.0 && dp.is_finite()) {
            return Err(fail(format!(
                "interpolated (d ln rho / d ln P)_T = {dp} is not positive"
            )));
        }
        let chi_rho = 1.0 / dp;
        let chi_t = -m.ln_rho.d_ln_t / dp;
        let cp = m.s.d_ln_t;
        let gamma1 = chi_rho / (1.0 - chi_t * grad_ad.val);
        let cv = cp * chi_rho / gamma1;
        let mu = (m.ln_rho.val + ln_t - ln_p).exp() * K_BOLTZMANN_CGS / M_U_CGS;
        let state = EosState {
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
            mu,
            frac_table: 1.0,
        };
        let all = [
            state.ln_rho.val,
            state.ln_rho.d_ln_p,
            state.ln_rho.d_ln_t,
            state.s.val,
            state.s.d_ln_p,
            state.s.d_ln_t,
            state.u.val,
            state.u.d_ln_p,
            state.u.d_ln_t,
            grad_ad.val,
            grad_ad.d_ln_p,
            grad_ad.d_ln_t,
            chi_t,
            gamma1,
            cv,
            mu,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(fail("non-finite result".into()));
        }
        Ok(state)
    }
}
