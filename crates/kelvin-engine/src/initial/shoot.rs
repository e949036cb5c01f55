//! The guess of an initial model: hydrostatic equilibrium integrated inwards from the
//! boundary (module doc, step 1).

use super::*;

/// One point of a shooting profile.
#[derive(Debug, Clone, Copy)]
pub(super) struct Point {
    pub(super) m_ext: f64,
    pub(super) r: f64,
    pub(super) ln_p: f64,
    pub(super) ln_t: f64,
}

/// Outcome of one inward integration.
pub(super) struct Shot {
    /// true if the envelope mass was used up at r ≥ R_core.
    pub(super) reached_core: bool,
    /// A continuous measure of how the shot ended, positive iff it reached the core:
    /// (r_base − R_core)/R_core where the envelope mass ran out at r_base, −(m − M_core)/M_env
    /// for the mass m left at R_core; NaN for other ends. A root finder's guide.
    pub(super) miss: f64,
    pub(super) profile: Vec<Point>,
    /// L from ∇_rad = ∇_ad at the radiative–convective boundary of the guess.
    pub(super) l_rcb: f64,
    pub(super) ln_p_b: f64,
}

/// Step of the shooting integration in ln P where r and m change slowly. 0.2 (was 0.1):
/// the shot is the Newton solve's guess and the bound test of the entropy search; on 60
/// population planets the final radii moved by ≤ 7e-5 relative and the search took 15 %
/// less time.
pub(super) const H_LNP: f64 = 0.2;
/// Largest relative change of r or m over one shooting step (see [`shoot`]).
pub(super) const MAX_REL_CHANGE: f64 = 0.2;
/// Smallest shooting step in ln P (with MAX_POINTS steps, a shot that needs less ends
/// unresolved: "not at the core").
pub(super) const H_LNP_MIN: f64 = 1e-7;
/// The rest of a shot is integrated at constant density when it ends within this interval
/// in ln P (see [`shoot`]): ρ then changes by < 0.1 % (d ln ρ / d ln P = 1/Γ₁ < 1).
pub(super) const DLNP_CONSTANT_DENSITY: f64 = 1e-3;
pub(super) const MAX_POINTS: usize = 20_000;
pub(super) const LN_P_MAX: f64 = 46.0; // P = 1e20 dyn cm⁻²: far beyond any envelope base.

/// The fixed data of one shot: the planet, the base-zone entropy s_c and the boundary
/// temperature T_b of the isothermal layer over the adiabat.
struct Shooter<'s, 'a> {
    set: &'s Setup<'a>,
    s_c: f64,
    ln_t_b: f64,
}

/// The RK4 stages of one shooting step of length `h` (halved until no stage overshoots).
struct Stages {
    h: f64,
    k2m: f64,
    k2r: f64,
    k3m: f64,
    k3r: f64,
    /// The adiabat guess at the end of the step.
    g4: (f64, f64, f64),
    /// ln T and ln ρ at the end of the step.
    t4: f64,
    rho4: f64,
    /// m and r of the third stage, at the end of the step.
    m3: f64,
    r3: f64,
}

/// dm/d ln P and dr/d ln P of hydrostatic equilibrium at (ln P, m, r, ln ρ).
fn deriv(ln_p: f64, m: f64, r: f64, ln_rho: f64) -> (f64, f64) {
    let p = ln_p.exp();
    let dm = -4.0 * PI * r.powi(4) * p / (G_CGS * m);
    let dr = -r * r * p / (G_CGS * m * ln_rho.exp());
    (dm, dr)
}

impl Shot {
    /// A shot that ended with `reached_core` and `miss` (see the fields).
    fn end(reached_core: bool, miss: f64, profile: Vec<Point>, l_rcb: f64, ln_p_b: f64) -> Self {
        Shot {
            reached_core,
            miss,
            profile,
            l_rcb,
            ln_p_b,
        }
    }
}

impl Shooter<'_, '_> {
    /// The isothermal layer T = T_b at ln P: (ln ρ, s).
    fn isothermal(&self, ln_p: f64) -> Result<(f64, f64), PhysicsError> {
        let st = self
            .set
            .planet
            .phys
            .eos
            .eval_pt(self.set.planet.comp, ln_p, self.ln_t_b)
            .map_err(|source| PhysicsError::Eos { zone: 0, source })?;
        Ok((st.ln_rho.val, st.s.val))
    }

    /// ln T on the adiabat at ln P, or, when the adiabat cannot be evaluated there (it runs
    /// below the EOS tables, e.g. a cold adiabat at the low boundary pressure) but is
    /// certainly colder than T_b (s(P, T_b) > s_c, s increasing with T), a marker one e-fold
    /// below T_b: the guess then follows the isothermal layer, which does not need it.
    /// Returns (ln T, ∇_ad, ln ρ), ln ρ being the adiabat's at that ln T (NaN for the marker).
    fn adiabat_or_colder(&self, ln_p: f64, guess: f64) -> Result<(f64, f64, f64), PhysicsError> {
        match adiabat_point(
            self.set.planet.phys,
            self.set.planet.comp,
            ln_p,
            self.s_c,
            guess,
        ) {
            Ok((lt, gad, lr)) => Ok((lt, gad.clamp(0.0, 1.0), lr)),
            Err(e) => match self.isothermal(ln_p) {
                Ok((_, s_b)) if s_b > self.s_c => Ok((self.ln_t_b - 1.0, 0.0, f64::NAN)),
                _ => Err(e),
            },
        }
    }

    /// T(P) = max(T_b, T_ad(P)); returns (ln T, ln ρ). The guess carries the last adiabat
    /// point (ln P, ln T, ∇_ad) for a first-order extrapolation.
    fn state_at(&self, ln_p: f64, g: &mut (f64, f64, f64)) -> Result<(f64, f64), PhysicsError> {
        let guess = g.1 + g.2 * (ln_p - g.0);
        let (lt, gad, ln_rho_ad) = self.adiabat_or_colder(ln_p, guess)?;
        *g = (ln_p, lt, gad);
        if lt >= self.ln_t_b {
            // The adiabat's own state at (ln P, lt): no second EOS call.
            return Ok((lt, ln_rho_ad));
        }
        Ok((self.ln_t_b, self.isothermal(ln_p)?.0))
    }

    /// At the first point where the adiabat is hotter than T_b (the radiative–convective
    /// boundary), L from ∇_rad = ∇_ad: L = ∇_ad 16π a c G m T⁴ / (3 κ P) (KWW eq. 5.28).
    fn check_rcb(&self, at: (f64, f64, f64), found: &mut bool, l_rcb: &mut f64, ln_t_ad: f64) {
        let (ln_p, ln_t, m) = at;
        if !*found && ln_t_ad >= self.ln_t_b {
            *found = true;
            if let Ok(z) =
                solver::zone_state(self.set.planet.phys, self.set.planet.comp, ln_p, ln_t, 0)
            {
                *l_rcb = z.grad_ad
                    * 16.0
                    * PI
                    * kelvin_api::constants::A_RAD_CGS
                    * kelvin_api::constants::C_LIGHT_CGS
                    * G_CGS
                    * m
                    * (4.0 * ln_t - z.ln_kap - ln_p).exp()
                    / 3.0;
            }
        }
    }

    /// The RK4 stages of a step from (ln P, m, r) with first derivatives `k1`. The step is
    /// H_LNP unless r or m would change by more than the fraction MAX_REL_CHANGE over it
    /// (near a small core); a step whose intermediate state overshoots (m ≤ 0 or r ≤ 0) is
    /// halved, down to H_LNP_MIN.
    fn stages(
        &self,
        (ln_p, m, r): (f64, f64, f64),
        (k1m, k1r): (f64, f64),
        guess: (f64, f64, f64),
    ) -> Result<Stages, PhysicsError> {
        let rel = (k1r / r).abs().max((k1m / m).abs());
        let mut h = if rel * H_LNP > MAX_REL_CHANGE {
            (MAX_REL_CHANGE / rel).max(H_LNP_MIN)
        } else {
            H_LNP
        };
        loop {
            let mut g2 = guess;
            let (_, rho2) = self.state_at(ln_p + 0.5 * h, &mut g2)?;
            let (k2m, k2r) = deriv(ln_p + 0.5 * h, m + 0.5 * h * k1m, r + 0.5 * h * k1r, rho2);
            let (k3m, k3r) = deriv(ln_p + 0.5 * h, m + 0.5 * h * k2m, r + 0.5 * h * k2r, rho2);
            let mut g4 = g2;
            let (t4, rho4) = self.state_at(ln_p + h, &mut g4)?;
            let m3 = m + h * k3m;
            let r3 = r + h * k3r;
            let overshoot = m3 <= 0.0 || r3 <= 0.0 || !(k2m.is_finite() && k3m.is_finite());
            if overshoot && h > 2.0 * H_LNP_MIN {
                h *= 0.5;
                continue;
            }
            return Ok(Stages {
                h,
                k2m,
                k2r,
                k3m,
                k3r,
                g4,
                t4,
                rho4,
                m3,
                r3,
            });
        }
    }
}

/// Integrates hydrostatic equilibrium inwards in ln P from the boundary at radius `r_surf`
/// with luminosity `l` down the profile T(P) = max(T_b, T_ad(P; s_c)) until the envelope mass
/// is used up or r reaches the core (RK4; see the module doc, step 1). `keep` keeps the
/// profile (for a model); otherwise only how the shot ended.
pub(super) fn shoot(
    set: &Setup<'_>,
    r_surf: f64,
    l: f64,
    s_c: f64,
    keep: bool,
) -> Result<Shot, PhysicsError> {
    let m_p = set.m_core_g + set.m_env_g;
    let ctx = set.static_context(l, Mode::StaticEntropy(s_c));
    let bnd = solver::eval_boundary(&ctx, l, r_surf, m_p)?;
    let sh = Shooter {
        set,
        s_c,
        ln_t_b: bnd.ln_t,
    };
    let ln_t_b = sh.ln_t_b;
    let mut ln_t_ad = sh.adiabat_or_colder(bnd.ln_p, ln_t_b)?.0;
    let mut l_rcb = f64::NAN;
    let mut profile = Vec::new();
    let mut ln_p = bnd.ln_p;
    let mut m = m_p;
    let mut r = r_surf;
    let mut guess = (bnd.ln_p, ln_t_ad, 0.0);
    let (mut ln_t, mut ln_rho) = sh.state_at(ln_p, &mut guess)?;
    if keep {
        profile.push(Point {
            m_ext: 0.0,
            r,
            ln_p,
            ln_t,
        });
    }
    let mut found_rcb = false;
    sh.check_rcb((ln_p, ln_t, m), &mut found_rcb, &mut l_rcb, guess.1);
    let m_c = set.m_core_g;
    let r_c = set.r_core_cm;
    for _ in 0..MAX_POINTS {
        let (k1m, k1r) = deriv(ln_p, m, r, ln_rho);
        // Close to the end of the envelope (its mass used up, or r at the core) within a
        // ln P interval below DLNP_CONSTANT_DENSITY, P, T and ρ hardly change over the
        // rest: land with ρ constant, m(r) = m + (4π/3) ρ (r'³ − r³). This is the centre of
        // a coreless body around a small stand-in core, where P is nearly uniform while
        // r and m fall steeply (d ln r / d ln P = −H_P / r diverges), and an integration
        // in ln P would need vanishing steps.
        let dlnp_rest = ((m - m_c) / -k1m).min((r - r_c) / -k1r);
        if dlnp_rest.is_finite() && (0.0..DLNP_CONSTANT_DENSITY).contains(&dlnp_rest) {
            let r3_base = r.powi(3) - 3.0 * (m - m_c) / (4.0 * PI * ln_rho.exp());
            let r_base = r3_base.max(0.0).cbrt();
            if keep {
                profile.push(Point {
                    m_ext: set.m_env_g,
                    r: r_base.max(r_c),
                    ln_p,
                    ln_t,
                });
            }
            if !l_rcb.is_finite() {
                sh.check_rcb((ln_p, ln_t, m), &mut found_rcb, &mut l_rcb, ln_t_b + 1.0);
            }
            let miss = (r_base - r_c) / r_c;
            return Ok(Shot::end(r_base >= r_c, miss, profile, l_rcb, bnd.ln_p));
        }
        let st = sh.stages((ln_p, m, r), (k1m, k1r), guess)?;
        let h = st.h;
        if st.m3 <= 0.0 || st.r3 <= 0.0 {
            return Ok(Shot::end(false, f64::NAN, profile, l_rcb, bnd.ln_p));
        }
        let (k4m, k4r) = deriv(ln_p + h, st.m3, st.r3, st.rho4);
        let m_new = m + h / 6.0 * (k1m + 2.0 * st.k2m + 2.0 * st.k3m + k4m);
        let r_new = r + h / 6.0 * (k1r + 2.0 * st.k2r + 2.0 * st.k3r + k4r);
        if m_new <= m_c {
            let th = (m - m_c) / (m - m_new);
            let r_base = r + th * (r_new - r);
            if keep {
                profile.push(Point {
                    m_ext: set.m_env_g,
                    r: r_base,
                    ln_p: ln_p + th * h,
                    ln_t: ln_t + th * (st.t4 - ln_t),
                });
            }
            if !l_rcb.is_finite() {
                sh.check_rcb((ln_p, ln_t, m), &mut found_rcb, &mut l_rcb, ln_t_b + 1.0);
            }
            let miss = (r_base - r_c) / r_c;
            return Ok(Shot::end(
                r_base >= set.r_core_cm,
                miss,
                profile,
                l_rcb,
                bnd.ln_p,
            ));
        }
        if r_new < set.r_core_cm || !(r_new.is_finite() && m_new.is_finite()) {
            // The mass left where r crosses R_core (linear within the step).
            let th = (r - r_c) / (r - r_new);
            let m_at_core = m + th * (m_new - m);
            let miss = if m_at_core.is_finite() {
                -(m_at_core - m_c).max(0.0) / set.m_env_g
            } else {
                f64::NAN
            };
            return Ok(Shot::end(false, miss, profile, l_rcb, bnd.ln_p));
        }
        ln_p += h;
        m = m_new;
        r = r_new;
        ln_t = st.t4;
        ln_rho = st.rho4;
        guess = st.g4;
        ln_t_ad = st.g4.1;
        sh.check_rcb((ln_p, ln_t, m), &mut found_rcb, &mut l_rcb, ln_t_ad);
        if keep {
            profile.push(Point {
                m_ext: m_p - m,
                r,
                ln_p,
                ln_t,
            });
        }
        if ln_p > LN_P_MAX {
            break;
        }
    }
    Ok(Shot::end(false, f64::NAN, profile, l_rcb, bnd.ln_p))
}
