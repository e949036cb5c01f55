//! Checks of the solver shared by the engine's tests (stand-in physics) and the facade's
//! (the physics `kelvin evolve` runs): static set-ups, a perturbed model, an evolution
//! context, and the analytic Jacobian against central differences. Test support: these
//! assert and unwrap, and are not used by any run.
#![allow(clippy::unwrap_used, missing_docs)]

use crate::initial::{static_model_at_entropy, Setup, StaticModel};
use crate::mlt::{u_parameter, Convection, Transport};
use crate::solver::{assemble_with, Context, Mode, PlanetPhysics, System};
use crate::{Controls, Model, Physics};
use kelvin_api::constants::G_CGS;
use kelvin_api::constants::{AU_CGS, M_EARTH_CGS, YEAR_S};
use kelvin_api::irradiation::Irradiation;
use kelvin_api::Composition;

/// A static 4.9 M⊕ core + 0.1 M⊕ envelope at 0.1 AU at base entropy `s_kb`.
pub fn setup_static(
    phys: &Physics,
    comp: &Composition,
    controls: &Controls,
    s_kb: f64,
) -> StaticModel {
    let m_core = 4.9 * M_EARTH_CGS;
    let r_core = phys.core.radius_cm(m_core).unwrap();
    let a = 0.1 * AU_CGS;
    let set = Setup {
        planet: PlanetPhysics {
            phys,
            comp,
            irradiation: Irradiation {
                f_bol_erg_cm2_s: phys.host.f_bol_erg_cm2_s(0.0, a).unwrap(),
                bond_albedo: 0.0,
            },
        },
        m_core_g: m_core,
        r_core_cm: r_core,
        m_env_g: 0.1 * M_EARTH_CGS,
        r_hill_cm: 1e11,
        r_max_cm: 1e11,
        controls,
        domain_log: None,
    };
    static_model_at_entropy(&set, s_kb).unwrap()
}

/// The static model pushed away from equilibrium (ln T and L perturbed zone by zone) so that
/// every Jacobian term is exercised, and a previous-step entropy 1e-4 above the model's.
pub fn perturbed(sm: &StaticModel) -> (Model, Vec<f64>) {
    let mut model = sm.model.clone();
    for k in 0..model.n() {
        model.ln_t[k] += 0.01 * ((k as f64) * 0.7).sin();
        model.l[k] *= 1.0 + 0.05 * ((k as f64) * 1.3).cos();
    }
    let s_prev = sm.system.zones.iter().map(|z| z.s * (1.0 + 1e-4)).collect();
    (model, s_prev)
}

/// An evolution step of 10⁴ yr at 1 Myr and 0.1 AU from `model` with entropies `s_prev`.
pub fn evolve_context<'a>(
    phys: &'a Physics,
    comp: &'a Composition,
    model: &Model,
    s_prev: &'a [f64],
) -> Context<'a> {
    Context {
        planet: PlanetPhysics {
            phys,
            comp,
            irradiation: Irradiation {
                f_bol_erg_cm2_s: phys.host.f_bol_erg_cm2_s(0.0, 0.1 * AU_CGS).unwrap(),
                bond_albedo: 0.0,
            },
        },
        age_s: 1e6 * YEAR_S,
        l_scale: model.l[0].abs(),
        mode: Mode::Evolve {
            dt_s: 1e4 * YEAR_S,
            s_prev,
            t_base_prev: model.ln_t[model.n() - 1].exp() * 1.001,
            cv_mcore: 1e7 * 4.9 * M_EARTH_CGS,
            l_radio: 1e20,
        },
        boundary_guess: None,
    }
}

/// The analytic Jacobian with transport `tr` against central differences (step 1e-6 in each
/// unknown), entry by entry, every relative error below `tol`; transport rows whose
/// Schwarzschild branch flips under the perturbation are skipped. Returns the number of
/// convective faces.
pub fn fd_check(ctx: &Context<'_>, tr: &Transport, model: &Model, tol: f64) -> usize {
    let sys = assemble_with(ctx, tr, model, true).unwrap();
    let n = model.n();
    let ls = ctx.l_scale;
    let mut worst = 0.0_f64;
    for kv in 0..n {
        for iv in 0..4 {
            let h = 1e-6;
            let perturb = |sign: f64| -> Model {
                let mut m = model.clone();
                match iv {
                    0 => m.ln_r[kv] += sign * h,
                    1 => m.l[kv] += sign * h * ls,
                    2 => m.ln_p[kv] += sign * h,
                    _ => m.ln_t[kv] += sign * h,
                }
                m
            };
            let sp = assemble_with(ctx, tr, &perturb(1.0), false).unwrap();
            let sm = assemble_with(ctx, tr, &perturb(-1.0), false).unwrap();
            for kr in kv.saturating_sub(1)..(kv + 2).min(n) {
                let flips = |k: usize| {
                    k > 0
                        && (sp.faces[k].convective != sys.faces[k].convective
                            || sm.faces[k].convective != sys.faces[k].convective)
                };
                for ir in 0..4 {
                    if ir == 3 && flips(kr) {
                        continue;
                    }
                    let fd = (sp.f[kr][ir] - sm.f[kr][ir]) / (2.0 * h);
                    let an = if kr == kv {
                        sys.b[kr][ir][iv]
                    } else if kr + 1 == kv {
                        sys.c[kr][ir][iv]
                    } else {
                        sys.a[kr][ir][iv]
                    };
                    let scale = an.abs().max(fd.abs()).max(1e-3);
                    let err = (an - fd).abs() / scale;
                    worst = worst.max(err);
                    assert!(
                        err < tol,
                        "block ({kr},{kv}) entry ({ir},{iv}): analytic {an:e} vs FD {fd:e}"
                    );
                }
            }
        }
    }
    let conv = sys.faces.iter().filter(|f| f.convective).count();
    println!("FD Jacobian: worst relative error {worst:.2e}, {conv} convective faces");
    conv
}

/// Mixing-length convection with α = 2.
pub fn mlt() -> Transport {
    Transport {
        convection: Convection::Mlt,
        mlt_alpha: 2.0,
    }
}

/// Checks the face U of a system against KWW eq. 7.12 written out, and ∇_ad ≤ ∇ ≤ ∇_rad.
pub fn check_faces(ctx: &Context<'_>, model: &Model, sys: &System, alpha: f64) {
    for k in 1..model.n() {
        let f = &sys.faces[k];
        if !f.convective {
            continue;
        }
        assert!(
            f.grad >= f.grad_ad && f.grad <= f.grad_rad,
            "face {k}: {f:?}"
        );
        let (zu, z) = (&sys.zones[k - 1], &sys.zones[k]);
        let mean = |a: f64, b: f64| (0.5 * (a + b)).exp();
        let t = mean(model.ln_t[k - 1], model.ln_t[k]);
        let p = mean(model.ln_p[k - 1], model.ln_p[k]);
        let rho = mean(zu.ln_rho, z.ln_rho);
        let kap = mean(zu.ln_kap, z.ln_kap);
        let cp = mean(zu.cp.ln(), z.cp.ln());
        let delta = mean((-zu.dlnrho_dlnt).ln(), (-z.dlnrho_dlnt).ln());
        let m = model.m_face()[k];
        let g = G_CGS * m / (2.0 * model.ln_r[k]).exp();
        let u = u_parameter(t, g, cp, kap, rho, p, delta, alpha);
        let _ = ctx;
        assert!(
            (f.u_mlt / u - 1.0).abs() < 1e-10,
            "face {k}: U {} vs {u}",
            f.u_mlt
        );
    }
}

/// The Jacobian and face checks with α = 2 (efficient convection) and α = 1e-3 (inefficient:
/// U ≫ 1 in most faces, which exercises the ∂∇/∂U terms); returns the convective faces of
/// the first.
pub fn check_efficient_and_weak(ctx: &Context<'_>, model: &Model, tol: f64) -> usize {
    let conv = fd_check(ctx, &mlt(), model, tol);
    let sys = assemble_with(ctx, &mlt(), model, false).unwrap();
    check_faces(ctx, model, &sys, 2.0);
    let weak = Transport {
        mlt_alpha: 1e-3,
        ..mlt()
    };
    fd_check(ctx, &weak, model, tol);
    let sys = assemble_with(ctx, &weak, model, false).unwrap();
    check_faces(ctx, model, &sys, 1e-3);
    conv
}
