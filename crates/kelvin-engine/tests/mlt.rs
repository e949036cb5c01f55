//! Mixing-length convection (`convection = "mlt"`, Kippenhahn, Weigert & Weiss 2012 §7.2):
//! the cubic against its limits and identities, the analytic Jacobian against finite
//! differences, and an evolution against the adiabatic default.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop
)]

use kelvin_api::Composition;
use kelvin_engine::mlt::{mlt_gradient, u_parameter};
use kelvin_engine::testing::checks::{self as common, check_efficient_and_weak, setup_static};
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
