//! Set-ups shared by the stand-in solver tests (`solver_standin.rs`, `mlt.rs`).
#![allow(clippy::unwrap_used, dead_code)]

use kelvin_api::constants::{AU_CGS, M_EARTH_CGS, YEAR_S};
use kelvin_api::Composition;
use kelvin_engine::initial::{static_model_at_entropy, Setup, StaticModel};
use kelvin_engine::mlt::Transport;
use kelvin_engine::solver::{assemble_with, Context, Mode};
use kelvin_engine::*;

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
        phys,
        comp,
        m_core_g: m_core,
        r_core_cm: r_core,
        m_env_g: 0.1 * M_EARTH_CGS,
        f_bol: phys.host.f_bol_erg_cm2_s(0.0, a).unwrap(),
        albedo: 0.0,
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
        phys,
        comp,
        age_s: 1e6 * YEAR_S,
        f_bol: phys.host.f_bol_erg_cm2_s(0.0, 0.1 * AU_CGS).unwrap(),
        albedo: 0.0,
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
