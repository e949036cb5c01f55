//! Newton iteration on the Henyey system, with the trust limits of each correction.

use super::*;

/// Largest change of a face luminosity L_k in one Newton iteration, in units of
/// max(|L_k|, L_s) (the correction vector is scaled down to respect it). L enters the
/// residuals almost linearly (energy rows; ∇_rad ∝ L; Guillot 2010 eq. 49 is linear in
/// T_int⁴ ∝ L) and may change sign (net inward heating through the surface), so the limit
/// only guards against wild first iterates. At 0.5 (and still at 2) a start whose L must
/// move by tens to hundreds of L_s (the first step with mass loss, where the surface flux
/// turns inward) needed more iterations than allowed while the step-length control shrank
/// every other correction with it.
pub const NEWTON_L_MAX_CHANGE: f64 = 10.0;

/// Largest step of a negative radiative gradient ∇_rad = c L in one Newton iteration (see
/// the interior-flux limiter in [`newton`]).
pub const NEWTON_NEGATIVE_GRAD_STEP: f64 = 0.5;

/// A Newton iteration whose residual is above this fraction of the previous one made no
/// progress (see the step-length control in [`newton`]).
pub const NEWTON_NO_PROGRESS: f64 = 0.9;
/// Smallest step-length factor of the Newton step-length control.
pub const NEWTON_MIN_TRUST: f64 = 1.0 / 64.0;

/// A Newton iterate whose scaled residual is below this fraction of `tol_residual` and no
/// longer decreasing is accepted whatever the size of the correction (see [`newton`]).
pub const STALLED_RESIDUAL_FRACTION: f64 = 0.1;

/// The largest residual, with each energy row's round-off floor ([`System::e_floor`])
/// subtracted from its magnitude.
pub fn scaled_residual(sys: &System) -> f64 {
    let mut res = 0.0_f64;
    for (k, r) in sys.f.iter().enumerate() {
        let floor = sys.e_floor.get(k).copied().unwrap_or(0.0);
        for (i, x) in r.iter().enumerate() {
            let v = if i == 1 {
                (x.abs() - floor).max(0.0)
            } else {
                x.abs()
            };
            if v.is_nan() {
                return f64::NAN;
            }
            res = res.max(v);
        }
    }
    res
}

/// Why a Newton solve did not converge.
#[derive(Debug)]
pub enum NewtonFailure {
    /// A physics component failed at a trial state.
    Physics(PhysicsError),
    /// The Jacobian had a singular pivot block at this zone.
    Singular(usize),
    /// No convergence within the iteration budget.
    NotConverged {
        /// Largest residual at the last iteration.
        residual: f64,
        /// Largest correction at the last iteration.
        correction: f64,
    },
    /// A non-finite correction.
    NonFinite,
}

/// Result of a converged Newton solve.
pub struct NewtonResult {
    /// Iterations used.
    pub iterations: usize,
    /// The system at the converged state.
    pub system: System,
}

/// Newton tolerances and limits.
#[derive(Debug, Clone, Copy)]
pub struct NewtonSettings {
    /// Largest iterations.
    pub max_iterations: usize,
    /// Correction tolerance.
    pub tol_correction: f64,
    /// Residual tolerance.
    pub tol_residual: f64,
    /// Largest Δ ln per iteration.
    pub max_dln: f64,
}

/// Solves the system for `model` in place by damped Newton iteration, with the default
/// transport ([`Transport::default`]). On failure the model holds the last iterate (callers
/// keep their own copy to retry from).
pub fn newton(
    ctx: &Context<'_>,
    model: &mut Model,
    set: &NewtonSettings,
) -> Result<NewtonResult, NewtonFailure> {
    newton_with(ctx, &Transport::default(), model, set)
}

/// [`newton`] with the given transport prescription (e.g. [`Transport::from_controls`]).
pub fn newton_with(
    ctx: &Context<'_>,
    transport: &Transport,
    model: &mut Model,
    set: &NewtonSettings,
) -> Result<NewtonResult, NewtonFailure> {
    newton_reusing(ctx, transport, model, set, None)
}

/// [`newton_with`], assembling its first iterate into the vectors of `spare` (e.g. the
/// system of the step before) instead of allocating them: the same numbers.
pub fn newton_reusing(
    ctx: &Context<'_>,
    transport: &Transport,
    model: &mut Model,
    set: &NewtonSettings,
    mut spare: Option<System>,
) -> Result<NewtonResult, NewtonFailure> {
    let n = model.n();
    let ls = ctx.l_scale;
    let mut last_corr = f64::INFINITY;
    let mut last_res = f64::INFINITY;
    let mut prev_res = f64::INFINITY;
    let mut trust: f64 = 1.0;
    // Buffers kept across iterations: the last iterate's system (refilled by the next
    // assembly), the correction and the elimination's G blocks.
    let mut d: Vec<[f64; 4]> = Vec::with_capacity(n);
    let mut g_work: Vec<Block> = Vec::with_capacity(n);
    for iter in 0..=set.max_iterations {
        let sys = assemble_reusing(ctx, transport, model, true, spare.take())
            .map_err(NewtonFailure::Physics)?;
        let res = scaled_residual(&sys);
        if !res.is_finite() {
            return Err(NewtonFailure::NonFinite);
        }
        // Converged: both small; or one small and the other within its square root (the
        // quadratic phase); or both within their square roots while the residual no longer
        // decreases (the round-off floor of the tables, e.g. T Δs/Δt at tiny Δt).
        let floor = iter >= 2
            && res < set.tol_residual.sqrt()
            && last_corr < set.tol_correction.sqrt()
            && res > 0.5 * last_res;
        // Or the residual is a decade below its tolerance: every equation then holds to that
        // accuracy whatever the size of the last correction. Corrections need not shrink
        // there: they move along near-null directions of the Jacobian (L in a nearly
        // isothermal radiative layer, where ∇_rad ≪ ∇_ad and L hardly changes any
        // residual), and one more step from such a state can even leave it (L near zero at
        // the core at tiny Δt, where the Schwarzschild switch to ∇ = ∇_rad < 0 multiplies
        // the transport residual by ~1e9: Newton then cycled between the two).
        let stalled = iter >= 1 && res < STALLED_RESIDUAL_FRACTION * set.tol_residual;
        if (res < set.tol_residual && last_corr < set.tol_correction.sqrt())
            || (last_corr < set.tol_correction && res < set.tol_residual.sqrt())
            || floor
            || stalled
        {
            return Ok(NewtonResult {
                iterations: iter,
                system: sys,
            });
        }
        if iter == set.max_iterations {
            break;
        }
        last_res = res;
        d.clear();
        d.extend(sys.f.iter().map(|r| [-r[0], -r[1], -r[2], -r[3]]));
        blocktri::solve_with(&sys.a, &sys.b, &sys.c, &mut d, &mut g_work)
            .map_err(NewtonFailure::Singular)?;
        // Damping: keep every log correction within max_dln, and L changes within
        // NEWTON_L_MAX_CHANGE · max(|L|, L_s).
        // Step-length control: a correction that did not reduce the residual halves the
        // length of the next one (down to NEWTON_MIN_TRUST); progress restores it. This
        // breaks the two-cycles Newton falls into where ∇_ad changes steeply with T (the
        // SCvH95 H2 dissociation / PPT region near log T ≈ 4.3, log P ≈ 11.9).
        if iter > 0 {
            trust = if res > NEWTON_NO_PROGRESS * prev_res {
                (0.5 * trust).max(NEWTON_MIN_TRUST)
            } else {
                (2.0 * trust).min(1.0)
            };
        }
        prev_res = res;
        let mut alpha: f64 = trust;
        let mut corr = 0.0_f64;
        for k in 0..n {
            for (i, dv) in d[k].iter().enumerate() {
                if !dv.is_finite() {
                    return Err(NewtonFailure::NonFinite);
                }
                let lim = if i == 1 {
                    NEWTON_L_MAX_CHANGE * (model.l[k].abs() / ls).max(1.0)
                } else {
                    set.max_dln
                };
                let mag = if i == 1 {
                    dv.abs() / (model.l[k].abs() / ls).max(1e-3)
                } else {
                    dv.abs()
                };
                corr = corr.max(if i == 1 { dv.abs() } else { mag });
                if dv.abs() > lim {
                    alpha = alpha.min(lim / dv.abs());
                }
            }
        }
        // Inward flux in the interior: a face whose L turns negative is radiative with
        // ∇ = ∇_rad < 0 (Schwarzschild), and deep in the envelope, where κ P / T⁴ is large,
        // ∇_rad = c L is of order −1e5…−1e9 for L ~ −L_s: a linear step that overshoots a
        // near-zero L there (the base face at the first tiny time steps) multiplies the
        // transport residual by that. One iteration may lower L_k only down to
        // min(2 L_k, 0) − NEWTON_NEGATIVE_GRAD_STEP / c_k, i.e. ∇_rad by at most
        // NEWTON_NEGATIVE_GRAD_STEP below min(2 ∇_rad, 0).
        for k in 1..n {
            let c_k = sys.faces[k].grad_rad_per_l;
            let dl = d[k][1] * ls;
            if !(c_k.is_finite() && c_k > 0.0 && dl < 0.0) {
                continue;
            }
            let floor = (2.0 * model.l[k]).min(0.0) - NEWTON_NEGATIVE_GRAD_STEP / c_k;
            if model.l[k] > floor && model.l[k] + alpha * dl < floor {
                alpha = (model.l[k] - floor) / -dl;
            }
        }
        for k in 0..n {
            model.ln_r[k] += alpha * d[k][0];
            model.l[k] += alpha * d[k][1] * ls;
            model.ln_p[k] += alpha * d[k][2];
            model.ln_t[k] += alpha * d[k][3];
        }
        last_corr = corr;
        // Radii must stay ordered above the core.
        if model.ln_r[n - 1] <= model.r_core_cm.ln() {
            return Err(NewtonFailure::NotConverged {
                residual: res,
                correction: corr,
            });
        }
        spare = Some(sys);
    }
    Err(NewtonFailure::NotConverged {
        residual: last_res,
        correction: last_corr,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∇ as a function of x = ln(∇_rad/∇_ad) at ∇_ad = 0.3, with ∂∇/∂(ln ∇_rad).
    fn grad_of(x: f64) -> (f64, f64) {
        let gad = 0.3;
        let grad_rad = gad * x.exp();
        // Unknown 0 moves ln ∇_rad only: p_rad = ∇_rad, p_ad = 0.
        let (g, d) = schwarzschild_gradient(grad_rad, gad, &[grad_rad, 0., 0., 0., 0.], &[0.0; 5]);
        (g, d[0])
    }

    #[test]
    fn blended_gradient_is_the_schwarzschild_minimum_outside_the_band() {
        let d = GRAD_BLEND_HALF_WIDTH;
        for x in [-1.0, -2.0 * d, -d - 1e-9] {
            let (g, _) = grad_of(x);
            assert!((g - 0.3 * x.exp()).abs() < 1e-15, "x = {x}");
        }
        for x in [d + 1e-9, 2.0 * d, 1.0] {
            assert_eq!(grad_of(x).0, 0.3, "x = {x}");
        }
        // Inside the band it never exceeds the hard minimum and stays within e^(−δ/4) of it.
        for i in 0..=100 {
            let x = -d + 2.0 * d * i as f64 / 100.0;
            let (g, _) = grad_of(x);
            let hard = 0.3 * x.exp().min(1.0);
            assert!(g <= hard * (1.0 + 1e-12) && g >= hard * (-d / 4.0).exp() * (1.0 - 1e-12));
        }
    }

    #[test]
    fn blended_gradient_is_c1_and_its_partials_match_differences() {
        let d = GRAD_BLEND_HALF_WIDTH;
        // Continuity of value and slope at the band edges.
        for edge in [-d, d] {
            let (a, da) = grad_of(edge - 1e-10);
            let (b, db) = grad_of(edge + 1e-10);
            assert!((a - b).abs() < 1e-9, "value jumps at {edge}");
            assert!(
                (da - db).abs() < 1e-6,
                "slope jumps at {edge}: {da} vs {db}"
            );
        }
        // Partials against central differences in ln ∇_rad inside the band.
        for x in [-0.8 * d, -0.3 * d, 0.0, 0.4 * d, 0.9 * d] {
            let h = 1e-6;
            let fd = (grad_of(x + h).0 - grad_of(x - h).0) / (2.0 * h);
            let an = grad_of(x).1;
            assert!((fd - an).abs() < 1e-8, "x = {x}: {an} vs {fd}");
        }
    }
}
