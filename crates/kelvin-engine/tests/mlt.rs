//! Mixing-length convection (`convection = "mlt"`, Kippenhahn, Weigert & Weiss 2012 §7.2):
//! the cubic against its limits and identities, the analytic Jacobian against finite
//! differences, and an evolution against the adiabatic default.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop
)]

mod common;
use common::setup_static;
use kelvin_api::constants::G_CGS;
use kelvin_api::Composition;
use kelvin_engine::mlt::{mlt_gradient, u_parameter, Convection, Transport};
use kelvin_engine::solver::{assemble_with, Context, Mode, System};
use kelvin_engine::testing::standin_physics;
use kelvin_engine::*;

/// Residual of KWW eq. 7.18, (ξ − U)³ + (8U/9)(ξ² − U² − W), relative to the size of its
/// terms.
fn kww_cubic_residual(xi: f64, u: f64, w: f64) -> f64 {
    let r = (xi - u).powi(3) + (8.0 * u / 9.0) * (xi * xi - u * u - w);
    let scale = (xi - u).abs().powi(3) + (8.0 * u / 9.0) * (xi * xi + u * u + w.abs());
    r / scale
}

#[test]
fn cubic_limits_efficient_and_inefficient_convection() {
    let (gad, grad_rad) = (0.3, 0.9);
    let w = grad_rad - gad;
    // U → 0: efficient convection, ∇ → ∇_ad. The root is then ζ ≈ (8UW/9)^{1/3}, so
    // ∇ − ∇_ad ≈ ζ² ~ U^{2/3}.
    for u in [1e-3, 1e-6, 1e-9, 1e-12] {
        let s = mlt_gradient(gad, w, u);
        let expect = (8.0 * u * w / 9.0).cbrt().powi(2);
        assert!(s.grad > gad && s.grad < grad_rad);
        assert!(
            ((s.grad - gad) / expect - 1.0).abs() < 5.0 * u.cbrt(),
            "U = {u}: ∇ − ∇_ad = {:e}, leading order {expect:e}",
            s.grad - gad
        );
    }
    assert_eq!(mlt_gradient(gad, w, 0.0).grad, gad);
    // U → ∞: convection carries nothing, ∇ → ∇_rad; ζ ≈ W/(2U), so ∇_rad − ∇ ≈ (9/(8U)) ζ³
    // = 9W³/(64U⁴) (KWW eq. 7.9 with ζ³ = (8U/9)(∇_rad − ∇)).
    for u in [1e1, 3e1, 1e2] {
        let s = mlt_gradient(gad, w, u);
        let expect = 9.0 * w.powi(3) / (64.0 * u.powi(4));
        assert!(s.grad < grad_rad && s.grad > gad);
        assert!(
            ((grad_rad - s.grad) / expect - 1.0).abs() < 2.0 / u,
            "U = {u}: ∇_rad − ∇ = {:e}, leading order {expect:e}",
            grad_rad - s.grad
        );
    }
    assert!((mlt_gradient(gad, w, 1e6).grad - grad_rad).abs() < 1e-15);
    // Radiative side: ∇ = ∇_rad.
    let s = mlt_gradient(gad, -0.1, 1.0);
    assert!((s.grad - 0.2).abs() < 1e-15);
}

#[test]
fn cubic_solution_satisfies_kww_7_18_and_flux_conservation() {
    // Over many decades of U and W: ∇_ad ≤ ∇ ≤ ∇_rad, KWW eq. 7.18 holds in ξ, and the
    // root recovers a ζ planted in the cubic.
    for &gad in &[0.1, 0.3, 0.4] {
        for iw in -8..=2 {
            let w = 10f64.powi(iw) * 0.7;
            for iu in -10..=6 {
                let u = 10f64.powf(iu as f64 + 0.3);
                let s = mlt_gradient(gad, w, u);
                let grad_rad = gad + w;
                assert!(s.grad >= gad && s.grad <= grad_rad, "W = {w}, U = {u}");
                // KWW eq. 7.18 in its own variable ξ = ζ + U, and ∇ = ∇_ad + ξ² − U²
                // (eq. 7.17).
                let r = kww_cubic_residual(s.zeta + u, u, w);
                assert!(r.abs() < 1e-13, "W = {w}, U = {u}: residual {r:e}");
                let xi = s.zeta + u;
                let g17 = gad + (xi - u) * (xi + u);
                // (ξ² − U² loses ε ξ² to cancellation where U ≫ ζ: why the solver works in ζ.)
                assert!((g17 - s.grad).abs() < 8.0 * f64::EPSILON * (s.grad + xi * xi));
                // Flux conservation (KWW eq. 7.9 in ζ): ∇_rad − ∇ = (9/(8U)) ζ³.
                let lhs = grad_rad - s.grad;
                let rhs = 9.0 / (8.0 * u) * s.zeta.powi(3);
                assert!((lhs - rhs).abs() <= 1e-12 * w + 1e-15, "{lhs:e} vs {rhs:e}");
            }
        }
    }
    // A planted root: ζ = 0.01, U = 0.5 ⇒ W = ζ³ 9/(8U) + ζ² + 2Uζ.
    let (z, u) = (0.01_f64, 0.5_f64);
    let w = z.powi(3) * 9.0 / (8.0 * u) + z * z + 2.0 * u * z;
    let s = mlt_gradient(0.3, w, u);
    assert!((s.zeta - z).abs() < 1e-15, "{} vs {z}", s.zeta);
}

#[test]
fn cubic_partials_match_differences_and_are_continuous_at_the_schwarzschild_boundary() {
    let gad = 0.3;
    for &(w, u) in &[
        (0.5, 1e-4),
        (0.5, 1.0),
        (0.01, 0.3),
        (1e-3, 10.0),
        (2.0, 1e-2),
    ] {
        let s = mlt_gradient(gad, w, u);
        let hw = 1e-6 * w;
        let fd_w =
            (mlt_gradient(gad, w + hw, u).grad - mlt_gradient(gad, w - hw, u).grad) / (2.0 * hw);
        let hu = 1e-6 * u;
        let fd_u =
            (mlt_gradient(gad, w, u + hu).grad - mlt_gradient(gad, w, u - hu).grad) / (2.0 * hu);
        assert!(
            (s.dgrad_dw - fd_w).abs() < 1e-6 * fd_w.abs().max(1e-3),
            "∂∇/∂W at W = {w}, U = {u}: {} vs {fd_w}",
            s.dgrad_dw
        );
        assert!(
            (s.dgrad_du - fd_u).abs() < 1e-6 * fd_u.abs().max(1e-6),
            "∂∇/∂U at W = {w}, U = {u}: {} vs {fd_u}",
            s.dgrad_du
        );
    }
    // W → 0⁺: ∇ → ∇_rad and ∂∇/∂W → 1, the radiative side's slope (C¹ for U > 0).
    for u in [1e-2, 1.0, 100.0] {
        let s = mlt_gradient(gad, 1e-9 * u * u, u);
        assert!((s.grad - (gad + 1e-9 * u * u)).abs() < 1e-12);
        assert!((s.dgrad_dw - 1.0).abs() < 1e-3, "U = {u}: {}", s.dgrad_dw);
    }
}

#[test]
fn u_parameter_of_a_solar_like_convection_zone() {
    // Orders of magnitude of KWW §7.3 (and Fig. 7.1-style estimates): near the base of the
    // solar convection zone (T ≈ 2e6 K, ρ ≈ 0.2 g cm⁻³, P ≈ 6e13 dyn cm⁻², κ ≈ 20 cm² g⁻¹,
    // g ≈ 5e4 cm s⁻², ideal monatomic gas c_P = 5R/(2μ), μ = 0.6, δ = 1, α = 2) convection is
    // very efficient, U ≪ 1, and ∇ − ∇_ad is tiny (KWW quote ~1e-7–1e-8 deep in the zone).
    let r_gas = 8.314e7;
    let cp = 2.5 * r_gas / 0.6;
    let u = u_parameter(2e6, 5e4, cp, 20.0, 0.2, 6e13, 1.0, 2.0);
    assert!(u > 1e-12 && u < 1e-6, "U = {u:e}");
    // ∇_rad/∇_ad of a few there: ∇ − ∇_ad ≈ (8UW/9)^{2/3} of order 1e-7 or below.
    let s = mlt_gradient(0.4, 1.0, u);
    assert!(
        s.grad - 0.4 < 1e-4 && s.grad - 0.4 > 0.0,
        "{}",
        s.grad - 0.4
    );
}

fn mlt() -> Transport {
    Transport {
        convection: Convection::Mlt,
        mlt_alpha: 2.0,
    }
}

/// Checks the face U of a system against KWW eq. 7.12 written out, and ∇_ad ≤ ∇ ≤ ∇_rad.
fn check_faces(ctx: &Context<'_>, model: &Model, sys: &System, alpha: f64) {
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
fn check_efficient_and_weak(ctx: &Context<'_>, model: &Model, tol: f64) -> usize {
    let conv = common::fd_check(ctx, &mlt(), model, tol);
    let sys = assemble_with(ctx, &mlt(), model, false).unwrap();
    check_faces(ctx, model, &sys, 2.0);
    let weak = Transport {
        mlt_alpha: 1e-3,
        ..mlt()
    };
    common::fd_check(ctx, &weak, model, tol);
    let sys = assemble_with(ctx, &weak, model, false).unwrap();
    check_faces(ctx, model, &sys, 1e-3);
    conv
}

#[test]
fn analytic_jacobian_matches_finite_differences_with_mlt() {
    let phys = standin_physics();
    let comp = Composition::cr16();
    let c = Controls {
        num_zones: 40,
        ..Controls::default()
    };
    let sm = setup_static(&phys, &comp, &c, 8.0);
    let (model, s_prev) = common::perturbed(&sm);
    let ctx = common::evolve_context(&phys, &comp, &model, &s_prev);
    let conv = check_efficient_and_weak(&ctx, &model, 1e-5);
    assert!(conv > 10, "only {conv} convective faces exercised");
}

#[cfg(feature = "cr16")]
mod cr16 {
    use super::*;
    use kelvin_engine::adapters::Cr16Tables;

    fn spec(max_age_yr: f64) -> PlanetSpec {
        PlanetSpec {
            a_au: Some(0.1),
            mass_loss: false,
            max_age_yr,
            ..PlanetSpec::with_total_mass(5.0, 0.02)
        }
    }

    #[test]
    fn analytic_jacobian_matches_finite_differences_with_mlt_and_scvh() {
        // The same check with the SCvH95 tables, where c_P and δ vary and their partials
        // come from the central differences of `solver::MLT_FD_STEP`.
        let tables = Cr16Tables::load().unwrap();
        let sp = spec(1e9);
        let phys = tables.physics_for(&sp).unwrap();
        let comp = Composition::cr16();
        let c = Controls {
            num_zones: 40,
            convection: Convection::Mlt,
            ..Controls::default()
        };
        let sm = setup_static(&phys, &comp, &c, 8.0);
        let model = sm.model.clone();
        let ctx = Context {
            phys: &phys,
            comp: &comp,
            age_s: 0.0,
            f_bol: phys
                .host
                .f_bol_erg_cm2_s(0.0, 0.1 * kelvin_api::constants::AU_CGS)
                .unwrap(),
            albedo: 0.0,
            l_scale: model.l[0].abs(),
            mode: Mode::StaticEntropy(8.0 * kelvin_engine::solver::S_UNIT),
            boundary_guess: None,
        };
        // Looser than the stand-in's 1e-5: the tables are C¹ only, so c_P and δ (first
        // derivatives of the tabulated fields) have kinks at cell edges.
        // With U ≫ 1 the finite-difference partials of c_P and δ (`solver::MLT_FD_STEP`)
        // enter the Jacobian.
        let conv = check_efficient_and_weak(&ctx, &model, 1e-3);
        assert!(conv > 10);
    }

    /// Keeps the history and the profile of the last accepted model.
    #[derive(Default)]
    struct LastProfile {
        rows: Vec<HistoryRow>,
        last: Option<Profile>,
    }

    impl Observer for LastProfile {
        fn on_step(&mut self, row: &HistoryRow) {
            self.rows.push(row.clone());
        }
        fn wants_profile(&self, _row: &HistoryRow) -> bool {
            true
        }
        fn on_profile(&mut self, _row: &HistoryRow, profile: &Profile) {
            self.last = Some(profile.clone());
        }
    }

    /// The run summary, history and final profile of the 5 M⊕ planet.
    fn run(
        tables: &Cr16Tables,
        convection: Convection,
        max_age_yr: f64,
    ) -> (RunSummary, Vec<HistoryRow>, Profile) {
        let sp = spec(max_age_yr);
        let phys = tables.physics_for(&sp).unwrap();
        let c = Controls {
            convection,
            ..Controls::default()
        };
        let mut rec = LastProfile::default();
        let s = evolve(&sp, &phys, &c, &mut rec).unwrap();
        assert_eq!(s.stop, StopReason::MaxAge, "{convection:?}: {s:?}");
        (s, rec.rows, rec.last.unwrap())
    }

    /// Radius [R⊕] of a history at the first row at or beyond `age_yr`.
    fn radius_at(rows: &[HistoryRow], age_yr: f64) -> f64 {
        rows.iter()
            .find(|r| r.star_age >= age_yr * (1.0 - 1e-9))
            .map(|r| r.radius_rearth)
            .unwrap()
    }

    #[test]
    fn mlt_evolution_stays_close_to_adiabatic_convection() {
        let tables = Cr16Tables::load().unwrap();
        let age = 1e9;
        let (sa, _, _) = run(&tables, Convection::Adiabatic, age);
        let (sm, _, prof) = run(&tables, Convection::Mlt, age);
        let ra = sa.final_row.as_ref().unwrap().radius_rearth;
        let rm = sm.final_row.as_ref().unwrap().radius_rearth;
        let rel = rm / ra - 1.0;
        println!(
            "5 M⊕, 2 %, 0.1 AU at {:.1e} yr: R_adiabatic = {ra:.5} R⊕, R_mlt = {rm:.5} R⊕ \
             ({:+.3} %); steps {} vs {}, Newton iterations {} vs {}, retries {} vs {}",
            age,
            100.0 * rel,
            sa.steps,
            sm.steps,
            sa.newton_iterations,
            sm.newton_iterations,
            sa.retries,
            sm.retries
        );
        // MLT convective faces are superadiabatic, never steeper than radiative.
        let mut conv = 0;
        for k in 1..prof.grad.len() {
            let (g, gad, grad_rad) = (prof.grad[k], prof.grad_ad[k], prof.grad_rad[k]);
            if grad_rad > gad {
                conv += 1;
                assert!(
                    g >= gad && g <= grad_rad,
                    "face {k}: ∇ {g}, ∇_ad {gad}, ∇_rad {grad_rad}"
                );
            }
        }
        assert!(conv > 0);
        // Superadiabatic gradients raise the temperature of a given entropy's envelope
        // only near the top of the convection zone, where U is not small; the deep interior
        // convects almost adiabatically (U ≪ 1), so the radius barely moves. 5 % bounds the
        // effect of a modest change in the outer envelope's T–P relation.
        assert!(rel.abs() < 0.05, "radius changed by {:.2} %", 100.0 * rel);
    }

    /// The numbers of the report: radii at 0.1, 1 and 10 Gyr with and without MLT
    /// (`cargo test --release -p kelvin-engine --test mlt -- --ignored --nocapture`).
    #[test]
    #[ignore = "two 10 Gyr evolutions; run by hand for the report"]
    fn mlt_against_adiabatic_to_10_gyr() {
        let tables = Cr16Tables::load().unwrap();
        let (sa, ra, _) = run(&tables, Convection::Adiabatic, 1e10);
        let (sm, rm, _) = run(&tables, Convection::Mlt, 1e10);
        for age in [1e7, 1e8, 1e9, 1e10] {
            let (a, m) = (radius_at(&ra, age), radius_at(&rm, age));
            println!(
                "{age:.0e} yr: adiabatic {a:.5} R⊕, MLT {m:.5} R⊕ ({:+.3} %)",
                100.0 * (m / a - 1.0)
            );
            assert!((m / a - 1.0).abs() < 0.05);
        }
        println!(
            "steps {} vs {}, Newton iterations {} vs {}, retries {} vs {}, wall {:.2} s vs {:.2} s",
            sa.steps,
            sm.steps,
            sa.newton_iterations,
            sm.newton_iterations,
            sa.retries,
            sm.retries,
            sa.wall_time_s,
            sm.wall_time_s
        );
    }
}
