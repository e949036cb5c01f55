#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Tests of the CR16 escape model against Murray-Clay et al. (2009) numbers.

use approx::assert_relative_eq;
use kelvin_api::constants::{AU_CGS, G_CGS, M_JUPITER_CGS, M_SUN_CGS, R_JUPITER_CGS};
use kelvin_planet::escape::erkaev07::{k_tide, r_hill_cm};
use kelvin_planet::escape::murray_clay09::{energy_limited_g_s, rr_limited_g_s, sound_speed_cm_s};
use kelvin_planet::escape::{
    r_euv_cm, EscapeError, EscapeInput, EscapeMode, EscapeParams, EscapeRegime, MurrayClay09,
};

/// MC09 fiducial hot Jupiter: 0.7 M_J, 1.4 R_J (docs/physics-params.md §6).
fn mc09_m() -> f64 {
    0.7 * M_JUPITER_CGS
}
fn mc09_r() -> f64 {
    1.4 * R_JUPITER_CGS
}

fn rr(f: f64) -> f64 {
    rr_limited_g_s(f, mc09_m(), mc09_r(), 20.0, 2.7e-13, 1e4).unwrap()
}

fn el(eps: f64, f: f64) -> f64 {
    energy_limited_g_s(eps, f, mc09_r(), mc09_r(), mc09_m(), 1.0).unwrap()
}

#[test]
fn rr_limited_rates_of_the_mc09_fiducial_planet() {
    // docs/physics-params.md §6: CR16 eq. 3 for the fiducial planet with R_EUV = R_p gives
    // 1.12e11, 5.29e11, 3.74e12 g/s at F = 450, 1e4, 5e5 erg cm⁻² s⁻¹ (2 %).
    for (f, want) in [(450.0, 1.12e11), (1e4, 5.29e11), (5e5, 3.74e12)] {
        assert_relative_eq!(rr(f), want, max_relative = 0.02);
    }
    // Its pieces: c_s = 12.8 km/s, λ_b = GM/(c_s² R_p) = 5.37 (MC09 quote 5.49 for their
    // R_p ≈ 1e10 cm), σ_ν₀ = 1.89e-18 cm².
    let cs = sound_speed_cm_s(1e4).unwrap();
    assert_relative_eq!(cs, 12.8e5, max_relative = 0.01);
    assert_relative_eq!(
        G_CGS * mc09_m() / (cs * cs * mc09_r()),
        5.37,
        max_relative = 0.01
    );
    let model = MurrayClay09::new(EscapeParams::default()).unwrap();
    assert_relative_eq!(model.sigma_nu0_cm2(), 1.89e-18, max_relative = 0.01);
}

#[test]
fn rr_limited_is_the_lesser_at_t_tauri_fluxes_with_mc09_efficiency() {
    // MC09 (abstract): ~2e10 g/s on the main sequence (F ≈ 450) and ~2e12 g/s at T-Tauri
    // fluxes (5e5); Ṁ ∝ F^0.9 (≈ energy-limited) below ~1e4 and ∝ F^0.6 (rr-limited) above.
    // With MC09's own energy-limited estimate (all absorbed energy lifts gas, ε = 1) the
    // lesser of the two rates reproduces this within a factor 2 at both ends.
    let low = el(1.0, 450.0).min(rr(450.0));
    let high = el(1.0, 5e5).min(rr(5e5));
    assert_eq!(
        low,
        el(1.0, 450.0),
        "energy-limited must be the lesser at 450"
    );
    assert_eq!(high, rr(5e5), "rr-limited must be the lesser at 5e5");
    assert!(low > 1e10 && low < 4e10, "MS rate {low:e} vs MC09 ~2e10");
    assert!(
        high > 1e12 && high < 4e12,
        "T-Tauri rate {high:e} vs MC09 ~2e12"
    );
    // The crossover lies within a factor ~10 of MC09's 1e4 erg cm⁻² s⁻¹:
    // ε π F R³/(GM) = rr(F) ⇒ F_x = (rr(1)·GM/(ε π R³))² with rr ∝ F^½.
    let fx = |eps: f64| (rr(1.0) / el(eps, 1.0)).powi(2);
    let fx1 = fx(1.0);
    assert!(fx1 > 3e3 && fx1 < 1e5, "crossover at {fx1:e}");
    // CR16's ε = 0.1 moves it up by ε⁻² = 100 (EL ∝ εF, rr ∝ F^½).
    assert_relative_eq!(fx(0.1) / fx1, 100.0, max_relative = 1e-12);
}

#[test]
fn rate_scalings() {
    // rr ∝ F^½ (CR16 eq. 3), energy-limited ∝ F (CR16 eq. 1).
    assert_relative_eq!(rr(4e4) / rr(1e4), 2.0, max_relative = 1e-14);
    assert_relative_eq!(el(0.1, 4e4) / el(0.1, 1e4), 4.0, max_relative = 1e-14);
}

fn input(a_au: f64) -> EscapeInput {
    EscapeInput {
        m_p_g: mc09_m(),
        r_visible_cm: mc09_r(),
        p_visible: 2e5,
        t_visible_k: 1300.0,
        f_xuv_erg_cm2_s: 1e4,
        a_cm: a_au * AU_CGS,
        m_star_g: M_SUN_CGS,
        age_s: 0.0,
        r_photo_cm: mc09_r(),
        l_int_erg_s: 0.0,
        t_eq_k: 0.0,
        m_core_g: 0.0,
        r_core_cm: 0.0,
    }
}

#[test]
fn tidal_factor_close_in_and_far_out() {
    // Erkaev et al. (2007): K = 1 − 3/(2ξ) + 1/(2ξ³), ξ = R_Hill/R_EUV,
    // R_Hill = a (M_p/(3 M_*))^(1/3). 0.7 M_J at 0.02 AU: R_Hill = 0.0606 a ≈ 1.81e10 cm.
    let model = MurrayClay09::new(EscapeParams::default()).unwrap();
    let close = model.rate(&input(0.02)).unwrap();
    let r_hill = 0.02 * AU_CGS * (mc09_m() / (3.0 * M_SUN_CGS)).powf(1.0 / 3.0);
    assert_relative_eq!(
        r_hill_cm(0.02 * AU_CGS, mc09_m(), M_SUN_CGS).unwrap(),
        r_hill,
        max_relative = 1e-14
    );
    let xi = r_hill / close.r_euv_cm;
    assert_relative_eq!(close.xi, xi, max_relative = 1e-14);
    assert_relative_eq!(
        close.k_tide,
        1.0 - 1.5 / xi + 0.5 / xi.powi(3),
        max_relative = 1e-14
    );
    assert!(close.k_tide < 0.9, "K = {} at 0.02 AU", close.k_tide);
    // The integer-1/3 slip (R_Hill = a) would give K ≈ 0.94 here, above the 0.9 bound:
    let slip = k_tide(
        0.02 * AU_CGS / close.r_euv_cm,
        0.02 * AU_CGS,
        close.r_euv_cm,
    )
    .unwrap();
    assert!(slip > 0.9, "slip K = {slip}");
    eprintln!(
        "K(0.02 AU) = {}, xi = {}, R_EUV/R_p = {}, slip K = {slip}",
        close.k_tide,
        close.xi,
        close.r_euv_cm / mc09_r()
    );
    // Far out K → 1.
    let far = model.rate(&input(100.0)).unwrap();
    assert!((far.k_tide - 1.0).abs() < 1e-3);
    // The tidal factor enhances the energy-limited rate by 1/K.
    assert_relative_eq!(
        close.mdot_energy_limited_g_s * close.k_tide,
        far.mdot_energy_limited_g_s * far.k_tide,
        max_relative = 1e-12
    );
}

#[test]
fn euv_radius_from_the_photosphere() {
    // CR16 eq. 2: R_EUV = R_p + H ln(P_photo/P_EUV), H = kT/(2 m_H g),
    // P_EUV = m_H G M/(σ R²) = m_H g/σ.
    use kelvin_api::constants::{K_BOLTZMANN_CGS, M_HYDROGEN_CGS};
    let sigma = 6e-18 * (20.0f64 / 13.6).powi(-3);
    let g = G_CGS * mc09_m() / mc09_r().powi(2);
    let (r_euv, floored, p_euv, h) = r_euv_cm(mc09_m(), mc09_r(), 2e5, 1300.0, sigma).unwrap();
    assert!(!floored);
    assert_relative_eq!(p_euv, M_HYDROGEN_CGS * g / sigma, max_relative = 1e-14);
    assert_relative_eq!(
        h,
        K_BOLTZMANN_CGS * 1300.0 / (2.0 * M_HYDROGEN_CGS * g),
        max_relative = 1e-14
    );
    assert_relative_eq!(
        r_euv,
        mc09_r() + h * (2e5 / p_euv).ln(),
        max_relative = 1e-14
    );
    // A hot Jupiter's EUV radius sits ~10 % above the optical one (P ratio ~1e8, ~19 H).
    assert!(r_euv / mc09_r() > 1.05 && r_euv / mc09_r() < 1.2);
    // P_photo < P_EUV: floored at R_p and flagged.
    let (r2, floored2, ..) = r_euv_cm(mc09_m(), mc09_r(), 0.1 * p_euv, 1300.0, sigma).unwrap();
    assert!(floored2);
    assert_eq!(r2, mc09_r());
}

#[test]
fn lesser_rate_and_regimes() {
    let model = MurrayClay09::new(EscapeParams::default()).unwrap();
    let r = model.rate(&input(0.05)).unwrap();
    assert_eq!(
        r.mdot_g_s,
        r.mdot_energy_limited_g_s.min(r.mdot_rr_limited_g_s)
    );
    let expect = if r.mdot_energy_limited_g_s <= r.mdot_rr_limited_g_s {
        EscapeRegime::EnergyLimited
    } else {
        EscapeRegime::RecombinationLimited
    };
    assert_eq!(r.regime, expect);
    // Very high flux: rr-limited wins even at ε = 0.1 (F_x ≈ 2e6 for this planet).
    let mut hi = input(0.05);
    hi.f_xuv_erg_cm2_s = 1e8;
    assert_eq!(
        model.rate(&hi).unwrap().regime,
        EscapeRegime::RecombinationLimited
    );
    // Low flux: energy-limited.
    let mut lo = input(0.05);
    lo.f_xuv_erg_cm2_s = 10.0;
    assert_eq!(model.rate(&lo).unwrap().regime, EscapeRegime::EnergyLimited);
    // Off, and zero flux.
    let off = MurrayClay09::new(EscapeParams {
        mode: EscapeMode::Off,
        ..EscapeParams::default()
    })
    .unwrap();
    let r = off.rate(&input(0.05)).unwrap();
    assert_eq!((r.mdot_g_s, r.regime), (0.0, EscapeRegime::None));
    let mut dark = input(0.05);
    dark.f_xuv_erg_cm2_s = 0.0;
    let r = model.rate(&dark).unwrap();
    assert_eq!((r.mdot_g_s, r.regime), (0.0, EscapeRegime::None));
}

#[test]
fn roche_lobe_overflow_is_a_typed_error() {
    let model = MurrayClay09::new(EscapeParams::default()).unwrap();
    // At 0.005 AU R_Hill ≈ 4.5e9 cm < R_p.
    match model.rate(&input(0.005)) {
        Err(EscapeError::RocheLobeOverflow { xi, .. }) => assert!(xi <= 1.0),
        other => panic!("expected RocheLobeOverflow, got {other:?}"),
    }
}

#[test]
fn bad_escape_input_is_a_typed_error() {
    let model = MurrayClay09::new(EscapeParams::default()).unwrap();
    type Case = (&'static str, fn(&mut EscapeInput));
    let cases: [Case; 7] = [
        ("m_p_g", |i| i.m_p_g = -1.0),
        ("r_p_cm", |i| i.r_visible_cm = 0.0),
        ("p_photo_dyn_cm2", |i| i.p_visible = f64::NAN),
        ("t_photo_k", |i| i.t_visible_k = -5.0),
        ("f_xuv_erg_cm2_s", |i| i.f_xuv_erg_cm2_s = -1.0),
        ("a_cm", |i| i.a_cm = f64::INFINITY),
        ("m_star_g", |i| i.m_star_g = 0.0),
    ];
    for (what, f) in cases {
        let mut i = input(0.05);
        f(&mut i);
        match model.rate(&i) {
            Err(EscapeError::InvalidInput { what: w, .. }) => assert_eq!(w, what),
            other => panic!("expected InvalidInput({what}), got {other:?}"),
        }
    }
    assert!(matches!(
        MurrayClay09::new(EscapeParams {
            efficiency: f64::NAN,
            ..EscapeParams::default()
        }),
        Err(EscapeError::InvalidInput {
            what: "efficiency",
            ..
        })
    ));
}

#[test]
fn escape_params_round_trip_through_toml() {
    let p = EscapeParams::default();
    let s = toml::to_string(&p).unwrap();
    let q: EscapeParams = toml::from_str(&s).unwrap();
    assert_eq!(p, q);
}

#[test]
fn rr_limited_rate_needs_its_sonic_point_above_r_euv() {
    // The MC09 hot Jupiter has λ = GM/(c_s² R) ≈ 5.4 (docs/physics-params.md §6): the rr-limited
    // rate applies. A 6 M⊕ planet puffed to 8 R⊕ has λ ≈ 0.5: its sonic point
    // GM/(2c_s²) lies inside R_EUV, MC09 eq. 20 does not describe it, energy-limited is imposed.
    let model = MurrayClay09::new(EscapeParams::default()).unwrap();
    let mut hi = input(0.05);
    hi.f_xuv_erg_cm2_s = 1e8;
    let r = model.rate(&hi).unwrap();
    assert!(
        r.lambda_euv > 2.0 && r.lambda_euv < 6.0,
        "λ = {}",
        r.lambda_euv
    );
    assert_eq!(r.regime, EscapeRegime::RecombinationLimited);
    let cs = sound_speed_cm_s(1e4).unwrap();
    let mut puffy = input(0.1);
    puffy.m_p_g = 6.0 * 5.972e27;
    puffy.r_visible_cm = 8.0 * 6.371e8;
    puffy.p_visible = 1e4;
    puffy.t_visible_k = 900.0;
    puffy.f_xuv_erg_cm2_s = 5e4;
    let r = model.rate(&puffy).unwrap();
    assert_relative_eq!(
        r.lambda_euv,
        G_CGS * puffy.m_p_g / (cs * cs * r.r_euv_cm),
        max_relative = 1e-12
    );
    assert!(r.lambda_euv < 2.0);
    assert!(r.mdot_rr_limited_g_s < r.mdot_energy_limited_g_s);
    assert_eq!(r.regime, EscapeRegime::EnergyLimited);
    assert_eq!(r.mdot_g_s, r.mdot_energy_limited_g_s);
    // CR16 §2.3 literally: the lesser of the two.
    let literal = MurrayClay09::new(EscapeParams {
        rr_requires_sonic_point_above_base: false,
        ..EscapeParams::default()
    })
    .unwrap();
    let r = literal.rate(&puffy).unwrap();
    assert_eq!(r.regime, EscapeRegime::RecombinationLimited);
}
