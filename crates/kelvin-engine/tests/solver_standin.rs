//! Numerical checks of the Henyey solver with the analytic stand-in physics.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop
)]

use kelvin_api::constants::{G_CGS, M_EARTH_CGS, YEAR_S};
use kelvin_api::Composition;
use kelvin_engine::mlt::Transport;
use kelvin_engine::remesh;
use kelvin_engine::solver::{self, Context, Mode};
use kelvin_engine::testing::checks::{self as common, setup_static};
use kelvin_engine::testing::standin_physics;
use kelvin_engine::*;
use std::f64::consts::PI;

#[test]
fn static_model_satisfies_hydrostatic_equilibrium_and_the_virial_theorem() {
    let phys = standin_physics();
    let comp = Composition::cr16();
    let c = Controls::default();
    let sm = setup_static(&phys, &comp, &c, 8.0);
    let m = &sm.model;
    let n = m.n();
    let mf = m.m_face();
    // Hydrostatic equilibrium, face by face, to the Newton tolerance (relative to P).
    let mut worst = 0.0_f64;
    for k in 1..n {
        let dp = m.ln_p[k].exp() - m.ln_p[k - 1].exp();
        let g =
            G_CGS * mf[k] * 0.5 * (m.dm[k - 1] + m.dm[k]) / (4.0 * PI * m.ln_r[k].exp().powi(4));
        worst = worst.max(((dp - g) / m.ln_p[k].exp()).abs());
    }
    assert!(
        worst < 10.0 * c.newton_tol_residual,
        "HSE residual {worst:e}"
    );
    // Virial theorem for an envelope over a core (from d(4πr³P)/dm = 3P/ρ − Gm/r):
    // ∫(3P/ρ) dm − ∫(Gm/r) dm = 4π(R³P_s − R_c³P_c).
    let mut thermal = 0.0;
    let mut grav = 0.0;
    for k in 0..n {
        let rho = sm.system.zones[k].ln_rho.exp();
        thermal += 3.0 * m.ln_p[k].exp() / rho * m.dm[k];
        let r3t = (3.0 * m.ln_r[k]).exp();
        let r3b = if k + 1 < n {
            (3.0 * m.ln_r[k + 1]).exp()
        } else {
            m.r_core_cm.powi(3)
        };
        let rc = (0.5 * (r3t + r3b)).cbrt();
        grav += G_CGS * (mf[k] - 0.5 * m.dm[k]) / rc * m.dm[k];
    }
    // Face pressures: the boundary pressure at the top, and the base zone's pressure plus the
    // half-zone overburden at the core surface.
    let p_s = sm.system.boundary.ln_p.exp();
    let p_c = m.ln_p[n - 1].exp()
        + G_CGS * m.m_core_g * 0.5 * m.dm[n - 1] / (4.0 * PI * m.r_core_cm.powi(4));
    let surface = 4.0 * PI * ((3.0 * m.ln_r[0]).exp() * p_s - m.r_core_cm.powi(3) * p_c);
    let rel = (thermal - grav - surface) / grav;
    println!("virial: thermal {thermal:.6e} grav {grav:.6e} surface {surface:.6e} rel {rel:.3e}");
    // The zone-centred quadrature of a second-order scheme on 200 zones: 1e-3 of ∫Gm/r dm.
    assert!(rel.abs() < 1e-3, "virial mismatch {rel:e}");
}

/// The analytic Jacobian of the adiabatic (Schwarzschild) transport against central
/// differences, every entry within 1e-5 relative.
fn fd_check(ctx: &Context<'_>, model: &Model) {
    common::fd_check(ctx, &Transport::default(), model, 1e-5);
}

#[test]
fn analytic_jacobian_matches_finite_differences_block_by_block() {
    let phys = standin_physics();
    let comp = Composition::cr16();
    let c = Controls {
        num_zones: 40,
        ..Controls::default()
    };
    let sm = setup_static(&phys, &comp, &c, 8.0);
    let (model, s_prev) = common::perturbed(&sm);
    let ctx = common::evolve_context(&phys, &comp, &model, &s_prev);
    fd_check(&ctx, &model);
    let ctx_static = Context {
        mode: Mode::StaticEntropy(8.0 * kelvin_engine::solver::S_UNIT),
        ..ctx
    };
    fd_check(&ctx_static, &model);

    // A net inward surface flux (L < 0 in the outer zones, L_1 = 0 at the top): the
    // boundary partials are taken with respect to L itself, so the FD check holds through
    // and across L = 0 (the perturbations ±h L_s move L_1 to either side of zero).
    let mut inward = model.clone();
    let l_ref = model.l[0].abs();
    for k in 0..inward.n() / 4 {
        inward.l[k] = -0.3 * l_ref * (k as f64 / 10.0);
    }
    let ctx_inward = Context {
        l_scale: l_ref,
        ..ctx
    };
    assert_eq!(inward.l[0], 0.0);
    fd_check(&ctx_inward, &inward);
    inward.l[0] = -0.2 * l_ref;
    fd_check(&ctx_inward, &inward);
}

fn standin_spec(mass_loss: bool) -> PlanetSpec {
    PlanetSpec {
        initial: InitialState::EntropyKb(8.0),
        mass_loss,
        ..PlanetSpec::with_total_mass(5.0, 0.02)
    }
}

/// Relative error of the energy budget of one stand-in track: ∫(L_int − L_radio) dt (the
/// trapezoid over the history) against the drop of E = Σ dm (u − Gm/r) + c_v M_c T_base,
/// and the track's own `rel_e_err` at its end.
fn energy_budget_error(c: &Controls) -> (f64, f64) {
    let phys = standin_physics();
    let mut rec = HistoryRecorder::default();
    let s = evolve(&standin_spec(false), &phys, c, &mut rec).unwrap();
    assert_eq!(s.stop, StopReason::MaxAge);
    let first = &rec.rows[0];
    let last = rec.rows.last().unwrap();
    let out = |r: &HistoryRow| r.l_int_erg_s - r.l_radio_erg_s;
    let radiated: f64 = rec
        .rows
        .windows(2)
        .map(|w| 0.5 * (out(&w[0]) + out(&w[1])) * w[1].dt * YEAR_S)
        .sum();
    let de = last.e_total_erg - first.e_total_erg;
    let rel = (de + radiated) / radiated;
    println!(
        "energy: {} steps, ΔE = {de:.6e}, ∫L dt = {radiated:.6e}, relative error {rel:.3e}",
        s.steps
    );
    (rel, last.rel_e_err)
}

#[test]
fn energy_budget_without_mass_loss_closes_at_second_order() {
    // BDF2's T ds/dt is second order in Δt, so the budget's error (its truncation error
    // against the exact Δu + PΔv) falls as Δt²: with every step target a quarter, Δt is
    // about a quarter and the error about 1/16. Asserted: ≥ 8× smaller (order ≥ 1.5), and
    // within 0.2 % of ∫L dt there (the bound first-order backward Euler met at the default).
    let (rel, reported) = energy_budget_error(&Controls::default());
    assert!((rel - reported).abs() < 1e-6);
    let d = Controls::default();
    let quarter = Controls {
        dt_target_dln_t: d.dt_target_dln_t / 4.0,
        dt_target_dln_r: d.dt_target_dln_r / 4.0,
        dt_target_dl: d.dt_target_dl / 4.0,
        dt_max_age_fraction: d.dt_max_age_fraction / 4.0,
        ..d
    };
    let (rel_q, _) = energy_budget_error(&quarter);
    assert!(rel_q.abs() < 2e-3);
    assert!(rel_q.abs() * 8.0 < rel.abs(), "{rel_q:.3e} vs {rel:.3e}");
}

#[test]
fn mass_removed_equals_integrated_mdot() {
    let phys = standin_physics();
    let mut rec = HistoryRecorder::default();
    let spec = standin_spec(true);
    let s = evolve(&spec, &phys, &Controls::default(), &mut rec).unwrap();
    let m0 = rec.rows[0].mass_mearth * M_EARTH_CGS;
    let m1 = rec.rows.last().unwrap().mass_mearth * M_EARTH_CGS;
    let integral: f64 = rec.rows[1..]
        .iter()
        .map(|r| r.mdot_g_s * r.dt * YEAR_S)
        .sum();
    println!(
        "mass loss: ∫Ṁdt = {integral:.10e} g, lost = {:.10e} g, M0 − M = {:.10e} g, stop {:?}",
        s.mass_lost_g,
        m0 - m1,
        s.stop
    );
    assert!(integral > 0.0);
    assert!((s.mass_lost_g / integral - 1.0).abs() < 1e-12);
    // The history's masses are the zone sums: equal to M0 − ∫Ṁdt to round-off of M_p.
    assert!(((m0 - m1) - integral).abs() < 1e-12 * m0);
    // No mass loss before the start age.
    for r in &rec.rows {
        if r.star_age < Controls::default().mass_loss_start_yr * (1.0 - 1e-9) {
            assert_eq!(r.mdot_g_s, 0.0);
        }
    }
}

#[test]
fn invalid_input_is_an_error_before_anything_runs() {
    let phys = standin_physics();
    for f in [0.0, 1.0, -0.5, 2.0] {
        let spec = PlanetSpec::with_total_mass(5.0, f);
        let e = evolve(&spec, &phys, &Controls::default(), &mut NullObserver).unwrap_err();
        assert!(matches!(e, EngineError::Input(_)), "{e}");
    }
    let spec = PlanetSpec::with_total_mass(-1.0, 0.1);
    assert!(matches!(
        evolve(&spec, &phys, &Controls::default(), &mut NullObserver),
        Err(EngineError::Input(_))
    ));
    let bad = Controls {
        dt_max_growth: 0.5,
        ..Controls::default()
    };
    assert!(matches!(
        evolve(&standin_spec(false), &phys, &bad, &mut NullObserver),
        Err(EngineError::Input(_))
    ));
}

#[test]
fn a_planet_stripped_by_strong_escape_stops_as_a_bare_core() {
    use kelvin_engine::testing::ConstantSun;
    use std::sync::Arc;
    let mut phys = standin_physics();
    phys.host = Arc::new(ConstantSun {
        l_xuv_erg_s: 1e-3 * kelvin_api::constants::L_SUN_CGS,
    });
    let spec = PlanetSpec {
        initial: InitialState::EntropyKb(7.0),
        ..PlanetSpec::with_total_mass(3.0, 0.005)
    };
    let s = evolve(&spec, &phys, &Controls::default(), &mut NullObserver).unwrap();
    match s.stop {
        StopReason::EnvelopeStripped { age_yr } => {
            assert!(age_yr > Controls::default().mass_loss_start_yr && age_yr < 1e10)
        }
        other => panic!("expected stripping, got {other:?}"),
    }
}

/// The start Newton takes after mass removal (`remesh::remap_to_exterior_mass` and
/// `remesh::radii_from_densities`): its mass-conservation rows hold to round-off, its
/// largest structure row is smaller than that of the zones' own states with re-integrated
/// pressures (`remesh::rebalance_pressure`, hydrostatic by construction but with volumes
/// that no longer match the densities), and Newton reaches the same model from both.
#[test]
fn mass_removal_start_satisfies_mass_conservation_and_converges_to_the_same_model() {
    let phys = standin_physics();
    let comp = Composition::cr16();
    let c = Controls::default();
    let sm = setup_static(&phys, &comp, &c, 8.0);
    let old = &sm.model;
    let p_b = sm.system.boundary.ln_p.exp();
    // 2 % of the envelope, as in a mass-loss step of the benchmark tracks.
    let mut own = old.clone();
    let mut s_prev: Vec<f64> = sm.system.zones.iter().map(|z| z.s).collect();
    let mut ds_prev = vec![0.0; s_prev.len()];
    let removed = remesh::remove_mass(&mut own, (&mut s_prev, &mut ds_prev), 0.02 * old.m_env_g());
    assert!(removed > 0.0);
    remesh::rebalance_pressure(&mut own, p_b);
    let mut remapped = own.clone();
    remesh::remap_to_exterior_mass(&mut remapped, old);
    assert!(remesh::radii_from_densities(&mut remapped, &phys, &comp));

    let ctx = common::evolve_context(&phys, &comp, old, &s_prev);
    let tr = Transport::default();
    let rows = |m: &Model| {
        let sys = solver::assemble_with(&ctx, &tr, m, false).unwrap();
        let mass = sys.f.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        let hse = sys.f.iter().skip(1).map(|r| r[2].abs()).fold(0.0, f64::max);
        (mass, hse)
    };
    let (mass_own, hse_own) = rows(&own);
    let (mass_remapped, hse_remapped) = rows(&remapped);
    println!("own start: mass {mass_own:.3e} hse {hse_own:.3e}; remapped: mass {mass_remapped:.3e} hse {hse_remapped:.3e}");
    assert!(
        mass_remapped < 1e-12,
        "mass-conservation row {mass_remapped:e}"
    );
    assert!(
        hse_remapped.max(mass_remapped) < hse_own.max(mass_own),
        "{hse_remapped:e} vs {mass_own:e}"
    );

    let set = solver::NewtonSettings {
        max_iterations: c.newton_max_iterations,
        tol_correction: c.newton_tol_correction,
        tol_residual: c.newton_tol_residual,
        max_dln: c.newton_max_dln,
    };
    let a = solver::newton_with(&ctx, &tr, &mut own, &set).unwrap();
    let b = solver::newton_with(&ctx, &tr, &mut remapped, &set).unwrap();
    println!(
        "Newton iterations: own start {}, remapped {}",
        a.iterations, b.iterations
    );
    for k in 0..own.n() {
        for (x, y) in [
            (own.ln_r[k], remapped.ln_r[k]),
            (own.ln_p[k], remapped.ln_p[k]),
            (own.ln_t[k], remapped.ln_t[k]),
        ] {
            assert!((x - y).abs() < 1e-6, "zone {k}: {x} vs {y}");
        }
    }
}
