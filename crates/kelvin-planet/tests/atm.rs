#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Tests of the Guillot (2010) atmosphere and the fixed-τ outer boundary.

mod common;

use approx::assert_relative_eq;
use common::{ConstKappa, FailingKappa, IdealGas, PowerLawKappa};
use kelvin_api::constants::{
    G_CGS, K_BOLTZMANN_CGS, M_JUPITER_CGS, M_U_CGS, R_JUPITER_CGS, SIGMA_SB_CGS,
};
use kelvin_api::Composition;
use kelvin_planet::atm::expint::{e1, e1_e2, e2};
use kelvin_planet::atm::{
    t_eq_from_flux, t_int_from_luminosity, temperature, AtmError, AtmInput, Guillot10,
    Guillot10Params, ThermalOpacity,
};
use std::f64::consts::PI;

// ---------------------------------------------------------------- E₁, E₂

/// (x, E₁(x), E₂(x)) to 10 decimals, as tabulated in Abramowitz & Stegun (1964) Table 5.1
/// (transcribed values re-checked against mpmath's arbitrary-precision `expint`, since the
/// printed table was not at hand).
const AS_TABLE_5_1: [(f64, f64, f64); 5] = [
    (0.01, 4.037_929_576_5, 0.949_670_538_0),
    (0.5, 0.559_773_594_8, 0.326_643_862_3),
    (1.0, 0.219_383_934_4, 0.148_495_506_8),
    (1.5, 0.100_019_582_4, 0.073_100_786_5),
    (2.0, 0.048_900_510_7, 0.037_534_261_8),
];

/// MESA's defaults of the irradiated grey atmosphere, on which these tests' reference values
/// were computed: κ_v = 4e-3 cm² g⁻¹ (`atm_irradiated_kap_v`), κ_th from the opacity passed in,
/// and a fine photosphere step (0.02 in ln P) for the analytic comparisons.
fn mesa_params() -> Guillot10Params {
    Guillot10Params {
        kappa_v_cm2_g: 4.0e-3,
        thermal_opacity: ThermalOpacity::Tables,
        photosphere_step_ln_p: 0.02,
        ..Guillot10Params::default()
    }
}

#[test]
fn exponential_integrals_match_abramowitz_stegun_table_5_1() {
    for (x, e1_ref, e2_ref) in AS_TABLE_5_1 {
        let (a, b) = e1_e2(x).unwrap();
        // Table rounding: 5e-11 absolute.
        assert!((a - e1_ref).abs() < 6e-11, "E1({x}) = {a}, table {e1_ref}");
        assert!((b - e2_ref).abs() < 6e-11, "E2({x}) = {b}, table {e2_ref}");
    }
    // A&S Table 5.1, large-x part: x e^x E₁(x) at x = 10 is 0.915 633 339 4 and
    // x e^x E₂(x) is 0.843 666 606 0.
    let x: f64 = 10.0;
    assert!((x * x.exp() * e1(x).unwrap() - 0.915_633_339_4).abs() < 6e-11);
    assert!((x * x.exp() * e2(x).unwrap() - 0.843_666_606_0).abs() < 6e-11);
    // E₂(0) = 1 (A&S 5.1.23); negative and NaN arguments rejected.
    assert_eq!(e2(0.0), Some(1.0));
    assert!(e1_e2(-1.0).is_none());
    assert!(e1_e2(f64::NAN).is_none());
}

#[test]
fn exponential_integral_branches_join_at_x_equal_one() {
    let below = e1_e2(1.0 - 1e-12).unwrap();
    let above = e1_e2(1.0 + 1e-12).unwrap();
    assert_relative_eq!(below.0, above.0, max_relative = 1e-11);
    assert_relative_eq!(below.1, above.1, max_relative = 1e-11);
}

// ---------------------------------------------------------------- T(τ)

#[test]
fn mesa_test_vector_grey_irradiated() {
    // MESA atm/test/test_output, test_grey_irradiated (docs/physics-params.md §2a):
    // κ_v = 4e-3, κ_th = 4.3649749e-3, τ = 2.9101127, T_eq = 1000 K, T_int = 900 K →
    // T = 1292.935 K.
    let gamma = 4e-3 / 4.364_974_9e-3;
    let t = temperature(2.910_112_7, gamma, 900.0, 1000.0).unwrap();
    assert_relative_eq!(t.t_k, 1292.935, max_relative = 1e-5);
}

#[test]
fn mesa_test_vector_through_the_fixed_tau_boundary() {
    // Same vector, through the full boundary solve with a constant κ_th: at M = 1.5 M_J,
    // R = 1.5743735 R_J and τ_b = 2.9101127 the boundary pressure must be MESA's fixed
    // P_surf = 1e6 dyn cm⁻² (to 1e-4: MESA's jovian constants differ from IAU 2015 in the
    // 5th digit) and T = 1292.935 K (1e-5).
    let m = 1.5 * M_JUPITER_CGS;
    let r = 1.574_373_5 * R_JUPITER_CGS;
    let l = 4.0 * PI * SIGMA_SB_CGS * r * r * 900f64.powi(4);
    let atm = Guillot10::new(Guillot10Params {
        tau_boundary: 2.910_112_7,
        ..mesa_params()
    })
    .unwrap();
    let input = AtmInput {
        l_erg_s: l,
        r_cm: r,
        m_g: m,
        t_eq_k: 1000.0,
        composition: Composition::cr16(),
    };
    let bc = atm
        .boundary(&input, &IdealGas { mu: 2.35 }, &ConstKappa(4.364_974_9e-3))
        .unwrap();
    assert_relative_eq!(bc.p_dyn_cm2(), 1.0e6, max_relative = 1e-4);
    assert_relative_eq!(bc.t_k(), 1292.935, max_relative = 1e-5);
    assert_relative_eq!(bc.t_int_k, 900.0, max_relative = 1e-12);
}

#[test]
fn no_irradiation_gives_the_eddington_grey_law() {
    // Guillot (2010) Eq. (49) with T_eq = 0: T⁴ = ¾ T_int⁴ (τ + ⅔).
    for tau in [0.0, 0.1, 2.0 / 3.0, 1.0, 10.0, 1e3] {
        let t = temperature(tau, 0.4, 500.0, 0.0).unwrap();
        let expect = (0.75 * 500f64.powi(4) * (tau + 2.0 / 3.0)).powf(0.25);
        assert_relative_eq!(t.t_k, expect, max_relative = 1e-14);
    }
}

#[test]
fn small_tau_limit_with_irradiation() {
    // Eq. (49) at τ → 0: e^(−γτ) → 1, E₂(0) = 1, so the bracket → ⅔ + 0 + 2γ/3 and
    // T⁴(0) = ½ T_int⁴ + ½ T_eq⁴ (1 + γ). The first correction is O(γτ ln γτ) ≈ 1e-10
    // at τ = 1e-12.
    for gamma in [0.05, 0.4, 1.0, 3.0] {
        let t = temperature(1e-12, gamma, 300.0, 1200.0).unwrap();
        let t4 = 0.5 * 300f64.powi(4) + 0.5 * 1200f64.powi(4) * (1.0 + gamma);
        assert_relative_eq!(t.t_k.powi(4), t4, max_relative = 1e-9);
    }
}

#[test]
fn large_tau_limit_with_irradiation() {
    // Eq. (49) at γτ → ∞: e^(−γτ) → 0 and τ² E₂(γτ) → 0, so the bracket → ⅔ + 2/(3γ) and
    // T⁴ → ¾ T_int⁴ (τ + ⅔) + ½ T_eq⁴ (1 + 1/γ). At γτ ≥ 100 the remainder is < e^−100.
    for (gamma, tau) in [(0.1, 1e3), (0.4, 1e3), (2.0, 100.0)] {
        let t = temperature(tau, gamma, 300.0, 1200.0).unwrap();
        let t4 =
            0.75 * 300f64.powi(4) * (tau + 2.0 / 3.0) + 0.5 * 1200f64.powi(4) * (1.0 + 1.0 / gamma);
        assert_relative_eq!(t.t_k.powi(4), t4, max_relative = 1e-14);
        // Irradiation only: the deep isotherm T⁴ = ½ T_eq⁴ (1 + 1/γ).
        let t = temperature(tau, gamma, 0.0, 1200.0).unwrap();
        assert_relative_eq!(
            t.t_k.powi(4),
            0.5 * 1200f64.powi(4) * (1.0 + 1.0 / gamma),
            max_relative = 1e-14
        );
    }
}

#[test]
fn temperature_partials_match_finite_differences() {
    let h: f64 = 1e-6;
    for (tau, gamma) in [
        (0.05, 0.3),
        (2.0 / 3.0, 0.4),
        (2.0, 1.5),
        (10.0, 0.05),
        (0.5, 8.0),
    ] {
        let t = temperature(tau, gamma, 400.0, 1100.0).unwrap();
        let lt4 = |ta: f64, ga: f64| 4.0 * temperature(ta, ga, 400.0, 1100.0).unwrap().t_k.ln();
        let d_tau = (lt4(tau * h.exp(), gamma) - lt4(tau * (-h).exp(), gamma)) / (2.0 * h);
        let d_gam = (lt4(tau, gamma * h.exp()) - lt4(tau, gamma * (-h).exp())) / (2.0 * h);
        assert!(
            (t.d_ln_t4_d_ln_tau - d_tau).abs() < 1e-7,
            "tau {tau} gamma {gamma}"
        );
        assert!(
            (t.d_ln_t4_d_ln_gamma - d_gam).abs() < 1e-7,
            "tau {tau} gamma {gamma}"
        );
        assert_relative_eq!(
            t.d_ln_t4_d_ln_t_int4 + t.d_ln_t4_d_ln_t_eq4,
            1.0,
            max_relative = 1e-14
        );
    }
}

#[test]
fn temperature_rejects_bad_input() {
    assert!(matches!(
        temperature(f64::NAN, 0.4, 100.0, 100.0),
        Err(AtmError::InvalidInput { what: "tau", .. })
    ));
    assert!(matches!(
        temperature(1.0, -0.4, 100.0, 100.0),
        Err(AtmError::InvalidInput { what: "gamma", .. })
    ));
    assert!(matches!(
        temperature(1.0, 0.4, -1.0, 100.0),
        Err(AtmError::InvalidInput {
            what: "t_int_k",
            ..
        })
    ));
    assert!(matches!(
        temperature(0.0, 0.4, 100.0, 100.0),
        Err(AtmError::InvalidInput { what: "tau", .. })
    ));
    assert!(matches!(
        temperature(1.0, 0.4, 0.0, 0.0),
        Err(AtmError::NoTemperature { .. })
    ));
}

#[test]
fn equilibrium_and_intrinsic_temperatures() {
    // T_eq⁴ = (1 − A) F / (4σ): F⊕ (1361 W m⁻²) with A = 0 gives 278.3 K (the FMB07-orbit
    // note's 278.6 K at 1 AU uses a slightly larger solar constant).
    let t = t_eq_from_flux(kelvin_api::constants::F_EARTH_CGS, 0.0).unwrap();
    assert_relative_eq!(t, 278.6, max_relative = 2e-3);
    let t_a = t_eq_from_flux(kelvin_api::constants::F_EARTH_CGS, 0.2).unwrap();
    assert_relative_eq!(t_a / t, 0.8f64.powf(0.25), max_relative = 1e-14);
    assert!(matches!(
        t_eq_from_flux(1e6, 1.0),
        Err(AtmError::InvalidInput {
            what: "bond_albedo",
            ..
        })
    ));
    assert!(matches!(
        t_eq_from_flux(-1.0, 0.0),
        Err(AtmError::InvalidInput {
            what: "flux_erg_cm2_s",
            ..
        })
    ));
    let r = 7e9;
    let l = 4.0 * PI * SIGMA_SB_CGS * r * r * 123f64.powi(4);
    assert_relative_eq!(
        t_int_from_luminosity(l, r).unwrap(),
        123.0,
        max_relative = 1e-14
    );
}

// ---------------------------------------------------------------- boundary

const MU: f64 = 2.35;

fn sub_neptune(l_erg_s: f64) -> AtmInput {
    AtmInput {
        l_erg_s,
        r_cm: 2.5 * 6.3781e8,
        m_g: 8.0 * 5.9722e27,
        t_eq_k: 900.0,
        composition: Composition::cr16(),
    }
}

#[test]
fn owen_power_law_boundary_pressure() {
    // With κ = 10^−7.32 P^0.68 T^0.45 (Rogers & Seager 2010; Owen's MESA boundary,
    // docs/physics-params.md §2d) the boundary pressure is P = [g τ / (10^−7.32 T^0.45)]^(1/1.68).
    let atm = Guillot10::new(mesa_params()).unwrap();
    for input in [sub_neptune(1e25), sub_neptune(1e22)] {
        let bc = atm
            .boundary(
                &input,
                &IdealGas { mu: MU },
                &PowerLawKappa::rogers_seager10(MU),
            )
            .unwrap();
        let g = G_CGS * input.m_g / input.r_cm.powi(2);
        assert_relative_eq!(bc.g_cgs, g, max_relative = 1e-14);
        let p = (g * (2.0 / 3.0) / (10f64.powf(-7.32) * bc.t_k().powf(0.45))).powf(1.0 / 1.68);
        assert_relative_eq!(bc.p_dyn_cm2(), p, max_relative = 1e-10);
        // And T_b is Guillot's T(τ_b, γ = κ_v/κ_th).
        let t = temperature(2.0 / 3.0, 4e-3 / bc.kappa_th_cm2_g, bc.t_int_k, 900.0).unwrap();
        assert_relative_eq!(bc.t_k(), t.t_k, max_relative = 1e-11);
        assert!(bc.iterations < 20, "{} iterations", bc.iterations);
    }
}

#[test]
fn constant_opacity_partials_are_owens_analytic_ones() {
    // κ = const: P_b = g τ_b / κ, so ∂lnP/∂lnR = −2, ∂lnP/∂lnM = +1, ∂lnP/∂lnL = 0 (the
    // partials of Owen's fixed-τ boundary, docs/physics-params.md §2d); T depends on L and R only
    // through T_int⁴ ∝ L R⁻²: ∂lnT/∂lnL = s_int/4, ∂lnT/∂lnR = −s_int/2, ∂lnT/∂lnM = 0.
    let atm = Guillot10::new(mesa_params()).unwrap();
    let input = sub_neptune(3e24);
    let bc = atm
        .boundary(&input, &IdealGas { mu: MU }, &ConstKappa(0.01))
        .unwrap();
    let t = temperature(2.0 / 3.0, 0.4, bc.t_int_k, 900.0).unwrap();
    let s_int = t.d_ln_t4_d_ln_t_int4;
    assert!((bc.d_ln_p_d_ln_r + 2.0).abs() < 1e-14);
    assert!((bc.d_ln_p_d_ln_m - 1.0).abs() < 1e-14);
    assert!(bc.d_ln_p_d_ln_l.abs() < 1e-14);
    assert_relative_eq!(bc.d_ln_t_d_ln_l, s_int / 4.0, max_relative = 1e-12);
    assert_relative_eq!(bc.d_ln_t_d_ln_r, -s_int / 2.0, max_relative = 1e-12);
    assert!(bc.d_ln_t_d_ln_m.abs() < 1e-14);
}

#[test]
fn boundary_partials_match_finite_differences() {
    let atm = Guillot10::new(Guillot10Params {
        tau_boundary: 2.0,
        ..mesa_params()
    })
    .unwrap();
    let eos = IdealGas { mu: MU };
    let kap = PowerLawKappa::rogers_seager10(MU);
    let h: f64 = 1e-5;
    for l in [1e26, 3e24, 1e22] {
        let base = sub_neptune(l);
        let bc = atm.boundary(&base, &eos, &kap).unwrap();
        let solve = |f: &dyn Fn(&mut AtmInput)| {
            let mut i = base;
            f(&mut i);
            let b = atm.boundary(&i, &eos, &kap).unwrap();
            (b.ln_p, b.ln_t)
        };
        let fd =
            |up: (f64, f64), dn: (f64, f64)| ((up.0 - dn.0) / (2.0 * h), (up.1 - dn.1) / (2.0 * h));
        let (dp_dl, dt_dl) = fd(
            solve(&|i| i.l_erg_s *= h.exp()),
            solve(&|i| i.l_erg_s *= (-h).exp()),
        );
        let (dp_dr, dt_dr) = fd(
            solve(&|i| i.r_cm *= h.exp()),
            solve(&|i| i.r_cm *= (-h).exp()),
        );
        let (dp_dm, dt_dm) = fd(
            solve(&|i| i.m_g *= h.exp()),
            solve(&|i| i.m_g *= (-h).exp()),
        );
        let tol = 1e-7;
        for (name, a, b) in [
            ("dlnP/dlnL", bc.d_ln_p_d_ln_l, dp_dl),
            ("dlnP/dlnR", bc.d_ln_p_d_ln_r, dp_dr),
            ("dlnP/dlnM", bc.d_ln_p_d_ln_m, dp_dm),
            ("dlnT/dlnL", bc.d_ln_t_d_ln_l, dt_dl),
            ("dlnT/dlnR", bc.d_ln_t_d_ln_r, dt_dr),
            ("dlnT/dlnM", bc.d_ln_t_d_ln_m, dt_dm),
        ] {
            assert!(
                (a - b).abs() < tol,
                "L = {l}: {name} analytic {a} vs FD {b}"
            );
        }
        // The opacity's P dependence makes ∂lnP/∂lnR differ from −2 (κ ∝ P^0.68 → about
        // −2/1.68 when T is fixed).
        assert!(bc.d_ln_p_d_ln_r > -1.3 && bc.d_ln_p_d_ln_r < -1.0);
    }
}

/// 4πσR² of [`sub_neptune`] [cm² erg s⁻¹ K⁻⁴ cm⁻²]: T_int⁴ = L / this.
fn sub_neptune_area_sigma() -> f64 {
    let r = sub_neptune(0.0).r_cm;
    4.0 * PI * SIGMA_SB_CGS * r * r
}

#[test]
fn net_inward_flux_follows_guillot_eq_49_with_negative_t_int4() {
    // Guillot (2010) Eq. 49 is linear in T_int⁴: T⁴ = ¾ T_int⁴ (⅔ + τ) + T⁴(T_int = 0). With
    // a constant κ the fixed-τ boundary is P_b = g τ_b / κ (column τ = κP/g) and T_b is that
    // T⁴ at γ = κ_v/κ, for either sign of T_int⁴, as long as T⁴ > 0.
    let atm = Guillot10::new(mesa_params()).unwrap();
    let eos = IdealGas { mu: MU };
    let kappa = 0.01;
    let tau = 2.0 / 3.0;
    let t_eq4 = 900f64.powi(4);
    for frac in [-0.5, -0.1, 0.0, 0.2] {
        let t_int4 = frac * t_eq4;
        let input = sub_neptune(t_int4 * sub_neptune_area_sigma());
        let bc = atm.boundary(&input, &eos, &ConstKappa(kappa)).unwrap();
        let irradiated = temperature(tau, 4e-3 / kappa, 0.0, 900.0)
            .unwrap()
            .t_k
            .powi(4);
        let t4 = 0.75 * t_int4 * (2.0 / 3.0 + tau) + irradiated;
        assert_relative_eq!(bc.t_k(), t4.powf(0.25), max_relative = 1e-12);
        assert_relative_eq!(bc.p_dyn_cm2(), bc.g_cgs * tau / kappa, max_relative = 1e-12);
        // T_int is reported with the sign of the flux.
        assert_relative_eq!(
            bc.t_int_k,
            frac.signum() * (frac.abs() * t_eq4).powf(0.25),
            max_relative = 1e-12
        );
    }
    // An inward flux the irradiation cannot carry (T⁴ ≤ 0 at τ_b) is a clear error: at
    // γ = 0.4, τ = ⅔ the irradiation bracket of Eq. 49 is below 2, so T_int⁴ = −2 T_eq⁴
    // (¾ T_int⁴ (⅔ + τ) = −2 T_eq⁴) outweighs ¾ T_eq⁴ B.
    let input = sub_neptune(-2.0 * t_eq4 * sub_neptune_area_sigma());
    assert!(matches!(
        atm.boundary(&input, &eos, &ConstKappa(kappa)),
        Err(AtmError::NoTemperature { .. })
    ));
}

#[test]
fn boundary_l_partials_are_regular_through_zero_flux() {
    // ∂(ln P_b, ln T_b)/∂L against central differences in L itself, for outward, zero and
    // inward net fluxes, with a P- and T-dependent opacity (Rogers & Seager 2010 power law).
    let atm = Guillot10::new(Guillot10Params {
        tau_boundary: 2.0,
        ..mesa_params()
    })
    .unwrap();
    let eos = IdealGas { mu: MU };
    let kap = PowerLawKappa::rogers_seager10(MU);
    let t_eq4 = 900f64.powi(4);
    let l_unit = 0.1 * t_eq4 * sub_neptune_area_sigma();
    for frac in [1.0, 0.01, 0.0, -0.01, -1.0, -3.0] {
        let l = frac * l_unit;
        let bc = atm.boundary(&sub_neptune(l), &eos, &kap).unwrap();
        let h = 1e-4 * l_unit;
        let up = atm.boundary(&sub_neptune(l + h), &eos, &kap).unwrap();
        let dn = atm.boundary(&sub_neptune(l - h), &eos, &kap).unwrap();
        let fd_p = (up.ln_p - dn.ln_p) / (2.0 * h);
        let fd_t = (up.ln_t - dn.ln_t) / (2.0 * h);
        let scale = 1.0 / l_unit;
        assert!(
            (bc.d_ln_p_d_l - fd_p).abs() < 1e-7 * scale,
            "L = {l:e}: dlnP/dL {} vs FD {fd_p}",
            bc.d_ln_p_d_l
        );
        assert!(
            (bc.d_ln_t_d_l - fd_t).abs() < 1e-7 * scale,
            "L = {l:e}: dlnT/dL {} vs FD {fd_t}",
            bc.d_ln_t_d_l
        );
        // T_b grows with L on either side of zero.
        assert!(bc.d_ln_t_d_l > 0.0);
        assert_relative_eq!(bc.d_ln_t_d_ln_l, l * bc.d_ln_t_d_l, max_relative = 1e-14);
    }
}

#[test]
fn boundary_with_a_guess_reaches_the_same_point() {
    let atm = Guillot10::new(mesa_params()).unwrap();
    let eos = IdealGas { mu: MU };
    let kap = PowerLawKappa::rogers_seager10(MU);
    let input = sub_neptune(1e24);
    let a = atm.boundary(&input, &eos, &kap).unwrap();
    let b = atm
        .boundary_from(&input, &eos, &kap, Some((a.ln_p + 0.3, a.ln_t - 0.1)))
        .unwrap();
    assert!((a.ln_p - b.ln_p).abs() < 1e-11 && (a.ln_t - b.ln_t).abs() < 1e-11);
}

#[test]
fn boundary_rejects_bad_input_and_propagates_opacity_errors() {
    let atm = Guillot10::new(mesa_params()).unwrap();
    let eos = IdealGas { mu: MU };
    let kap = ConstKappa(0.01);
    for (what, f) in [
        (
            "m_g",
            (|i: &mut AtmInput| i.m_g = -1.0) as fn(&mut AtmInput),
        ),
        ("m_g", |i| i.m_g = 0.0),
        ("r_cm", |i| i.r_cm = f64::NAN),
        ("l_erg_s", |i| i.l_erg_s = f64::NAN),
        ("t_eq_k", |i| i.t_eq_k = f64::INFINITY),
    ] {
        let mut input = sub_neptune(1e24);
        f(&mut input);
        match atm.boundary(&input, &eos, &kap) {
            Err(AtmError::InvalidInput { what: w, .. }) => assert_eq!(w, what),
            other => panic!("expected InvalidInput({what}), got {other:?}"),
        }
    }
    assert!(matches!(
        atm.boundary(&sub_neptune(1e24), &eos, &FailingKappa),
        Err(AtmError::Opacity { .. })
    ));
    assert!(matches!(
        Guillot10::new(Guillot10Params {
            kappa_v_cm2_g: 0.0,
            ..mesa_params()
        }),
        Err(AtmError::InvalidInput {
            what: "kappa_v_cm2_g",
            ..
        })
    ));
    assert!(matches!(
        Guillot10::new(Guillot10Params {
            tau_boundary: f64::NAN,
            ..mesa_params()
        }),
        Err(AtmError::InvalidInput {
            what: "tau_boundary",
            ..
        })
    ));
}

// ---------------------------------------------------------------- photospheres

/// Closed form of ∫ (τ + ⅔)^¼ / τ dτ: with u = (τ + ⅔)^¼ and b = (⅔)^¼,
/// Φ(u) = 4u + b ln((u − b)/(u + b)) − 2b arctan(u/b).
fn phi(tau: f64) -> f64 {
    let b = (2.0f64 / 3.0).powf(0.25);
    let u = (tau + 2.0 / 3.0).powf(0.25);
    4.0 * u + b * ((u - b) / (u + b)).ln() - 2.0 * b * (u / b).atan()
}

#[test]
fn photospheres_match_the_analytic_grey_atmosphere() {
    // Constant κ, ideal gas, no irradiation: P(τ) = gτ/κ, T⁴ = ¾T_int⁴(τ + ⅔), and
    // dr = −dτ/(κρ) = −(k T/(μ m_u g)) dτ/τ, so
    // r(τ) − R = (k T_int (¾)^¼ / (μ m_u g)) [Φ(τ_b) − Φ(τ)] exactly.
    let kappa = 0.01;
    let tau_b = 2.0;
    let atm = Guillot10::new(Guillot10Params {
        tau_boundary: tau_b,
        kappa_v_cm2_g: 4e-3,
        ..mesa_params()
    })
    .unwrap();
    let mut input = sub_neptune(1e24);
    input.t_eq_k = 0.0;
    let eos = IdealGas { mu: MU };
    let kap = ConstKappa(kappa);
    let bc = atm.boundary(&input, &eos, &kap).unwrap();
    let ph = atm.photospheres(&input, &bc, &eos, &kap).unwrap();
    let g = bc.g_cgs;
    let scale = K_BOLTZMANN_CGS * bc.t_int_k * 0.75f64.powf(0.25) / (MU * M_U_CGS * g);

    // Thermal photosphere τ = ⅔: T = T_int, P = g⅔/κ.
    let dr = scale * (phi(tau_b) - phi(2.0 / 3.0));
    assert_relative_eq!(ph.thermal.r_cm - input.r_cm, dr, max_relative = 1e-7);
    assert_relative_eq!(ph.thermal.tau, 2.0 / 3.0, max_relative = 1e-12);
    assert_relative_eq!(ph.thermal.t_k, bc.t_int_k, max_relative = 1e-8);
    // RK4 (h = 0.02 in ln P) integration error in τ(P): ~1e-10.
    assert_relative_eq!(
        ph.thermal.p_dyn_cm2,
        g * (2.0 / 3.0) / kappa,
        max_relative = 1e-8
    );
    eprintln!(
        "thermal dr rel err {:e}, visible dr rel err {:e}",
        (ph.thermal.r_cm - input.r_cm) / dr - 1.0,
        (ph.visible.r_cm - input.r_cm) / (scale * (phi(tau_b) - phi(kappa / 4e-3))) - 1.0
    );

    // Visible photosphere P = g/κ_v: τ = κ/κ_v = 2.5 > τ_b, i.e. below the boundary.
    let tau_v = kappa / 4e-3;
    assert!(ph.visible_below_boundary);
    assert_relative_eq!(ph.visible.tau, tau_v, max_relative = 1e-9);
    assert_relative_eq!(ph.visible.p_dyn_cm2, g / 4e-3, max_relative = 1e-12);
    let dr_v = scale * (phi(tau_b) - phi(tau_v));
    assert_relative_eq!(ph.visible.r_cm - input.r_cm, dr_v, max_relative = 1e-7);
    assert_relative_eq!(
        ph.visible.t_k,
        (0.75 * bc.t_int_k.powi(4) * (tau_v + 2.0 / 3.0)).powf(0.25),
        max_relative = 1e-10
    );
}

#[test]
fn photosphere_at_the_boundary_when_tau_b_is_two_thirds() {
    let atm = Guillot10::new(mesa_params()).unwrap();
    let eos = IdealGas { mu: MU };
    let kap = PowerLawKappa::rogers_seager10(MU);
    let input = sub_neptune(1e24);
    let bc = atm.boundary(&input, &eos, &kap).unwrap();
    let ph = atm.photospheres(&input, &bc, &eos, &kap).unwrap();
    assert_eq!(ph.thermal.r_cm, input.r_cm);
    assert_eq!(ph.thermal.p_dyn_cm2, bc.p_dyn_cm2());
    // The visible photosphere P = g/κ_v lies where τ_v = κ_v P/g = 1.
    assert_relative_eq!(
        ph.visible.p_dyn_cm2 * 4e-3 / bc.g_cgs,
        1.0,
        max_relative = 1e-12
    );
    // Above the boundary (P_v < P_b) means outside it, and at smaller τ.
    assert_eq!(
        ph.visible_below_boundary,
        ph.visible.p_dyn_cm2 > bc.p_dyn_cm2()
    );
    if !ph.visible_below_boundary {
        assert!(ph.visible.r_cm > input.r_cm && ph.visible.tau < bc.tau);
    } else {
        assert!(ph.visible.r_cm < input.r_cm && ph.visible.tau > bc.tau);
    }
    eprintln!(
        "visible below boundary: {}, r_v/R - 1 = {:e}",
        ph.visible_below_boundary,
        ph.visible.r_cm / input.r_cm - 1.0
    );
}

#[test]
fn photosphere_not_reached_is_an_error_not_a_nan() {
    // κ ∝ P^0.68: integrating dP/dτ = g/κ upward from τ_b = κP/g reaches P = 0 at
    // τ = τ_b · 0.68/1.68; for τ_b = 5 that is τ ≈ 2.0 > ⅔, so τ = ⅔ is never reached.
    let atm = Guillot10::new(Guillot10Params {
        tau_boundary: 5.0,
        ..mesa_params()
    })
    .unwrap();
    let eos = IdealGas { mu: MU };
    let kap = PowerLawKappa::rogers_seager10(MU);
    let input = sub_neptune(1e24);
    let bc = atm.boundary(&input, &eos, &kap).unwrap();
    assert!(matches!(
        atm.photospheres(&input, &bc, &eos, &kap),
        Err(AtmError::PhotosphereNotReached {
            target: "tau = 2/3",
            ..
        })
    ));
}

#[test]
fn params_round_trip_through_toml() {
    let p = mesa_params();
    let s = toml::to_string(&p).unwrap();
    let q: Guillot10Params = toml::from_str(&s).unwrap();
    assert_eq!(p, q);
    assert!(toml::from_str::<Guillot10Params>("tau_bondary = 1.0").is_err());
}

#[test]
fn objects_are_send_and_sync() {
    fn is<T: Send + Sync>() {}
    is::<Guillot10>();
    is::<kelvin_planet::MurrayClay09>();
    is::<kelvin_planet::HeavyCore>();
    is::<kelvin_planet::Host>();
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Boundary partials vs central differences over sub-Neptune to Jupiter states.
    #[test]
    fn boundary_partials_property(
        log10_l in 20.0f64..27.0,
        r_rearth in 1.5f64..15.0,
        m_mearth in 2.0f64..400.0,
        t_eq in 150.0f64..2200.0,
        tau_b in 0.3f64..5.0,
    ) {
        let atm = Guillot10::new(Guillot10Params { tau_boundary: tau_b, ..mesa_params() }).unwrap();
        let eos = IdealGas { mu: MU };
        let kap = PowerLawKappa::rogers_seager10(MU);
        let base = AtmInput {
            l_erg_s: 10f64.powf(log10_l),
            r_cm: r_rearth * 6.3781e8,
            m_g: m_mearth * 5.9722e27,
            t_eq_k: t_eq,
            composition: Composition::cr16(),
        };
        let bc = atm.boundary(&base, &eos, &kap).unwrap();
        let h: f64 = 1e-5;
        let at = |l: f64, r: f64, m: f64| {
            let i = AtmInput { l_erg_s: base.l_erg_s * l.exp(), r_cm: base.r_cm * r.exp(), m_g: base.m_g * m.exp(), ..base };
            let b = atm.boundary(&i, &eos, &kap).unwrap();
            (b.ln_p, b.ln_t)
        };
        let d = |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0) / (2.0 * h), (a.1 - b.1) / (2.0 * h));
        let (pl, tl) = d(at(h, 0.0, 0.0), at(-h, 0.0, 0.0));
        let (pr, tr) = d(at(0.0, h, 0.0), at(0.0, -h, 0.0));
        let (pm, tm) = d(at(0.0, 0.0, h), at(0.0, 0.0, -h));
        for (a, b) in [
            (bc.d_ln_p_d_ln_l, pl), (bc.d_ln_p_d_ln_r, pr), (bc.d_ln_p_d_ln_m, pm),
            (bc.d_ln_t_d_ln_l, tl), (bc.d_ln_t_d_ln_r, tr), (bc.d_ln_t_d_ln_m, tm),
        ] {
            proptest::prop_assert!((a - b).abs() < 1e-6, "analytic {} vs FD {}", a, b);
        }
    }
}
