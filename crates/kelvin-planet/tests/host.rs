#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Tests of the host star: bolometric flux, equivalent orbit, XUV histories.

use approx::assert_relative_eq;
use kelvin_api::constants::{AU_CGS, GYR_S, L_SUN_CGS, MYR_S};
use kelvin_planet::host::{
    Host, HostError, HostParams, LuminosityHistory, Orbit, SunUnit, XuvLaw, XuvScaling,
};

/// The default host with the IAU 2015 Sun (L☉ = 3.828e33 erg/s, F⊕ = L☉/4π AU²), the unit
/// these tests' expected fluxes and orbits are stated in.
fn iau() -> HostParams {
    HostParams {
        sun: SunUnit::Iau2015,
        ..HostParams::default()
    }
}

#[test]
fn ribas05_at_1_and_4p56_gyr() {
    let host = Host::new(iau()).unwrap();
    // Ribas et al. (2005) normalisation: 29.7 erg cm⁻² s⁻¹ at 1 AU and 1 Gyr.
    assert_relative_eq!(
        host.f_xuv_erg_cm2_s(GYR_S, AU_CGS).unwrap(),
        29.7,
        max_relative = 1e-12
    );
    // Present Sun (4.56 Gyr): ≈ 4.6 (docs/physics-params.md §4; a web source quotes 4.64).
    let now = host.f_xuv_erg_cm2_s(4.56 * GYR_S, AU_CGS).unwrap();
    assert_relative_eq!(now, 4.6, max_relative = 0.01);
    assert_relative_eq!(now, 4.64, max_relative = 0.02);
    // Ribas abstract: ~2.5× the present 2.5 Gyr ago and ~6× 3.5 Gyr ago (the law gives
    // 2.66× and 6.0×; tolerance from "~").
    let r25 = host.f_xuv_erg_cm2_s(2.06 * GYR_S, AU_CGS).unwrap() / now;
    let r35 = host.f_xuv_erg_cm2_s(1.06 * GYR_S, AU_CGS).unwrap() / now;
    assert_relative_eq!(r25, 2.5, max_relative = 0.1);
    assert_relative_eq!(r35, 6.0, max_relative = 0.05);
}

#[test]
fn ribas05_saturates_continuously_at_100_myr() {
    // docs/physics-params.md §4 quotes 503.9 erg cm⁻² s⁻¹ for the saturated value; the formula
    // 29.7 × 0.1^−1.23 = 29.7 × 16.982 = 504.4 (the note's 503.9 is an arithmetic slip of
    // 0.1 %), hence the 1.5e-3 tolerance.
    let host = Host::new(iau()).unwrap();
    let t = 100.0 * MYR_S;
    let below = host.f_xuv_erg_cm2_s(t * (1.0 - 1e-9), AU_CGS).unwrap();
    let above = host.f_xuv_erg_cm2_s(t * (1.0 + 1e-9), AU_CGS).unwrap();
    assert_relative_eq!(below, 503.9, max_relative = 1.5e-3);
    assert_relative_eq!(above, below, max_relative = 1e-8);
    for early in [0.0, 1.0 * MYR_S, 50.0 * MYR_S] {
        assert_eq!(host.f_xuv_erg_cm2_s(early, AU_CGS).unwrap(), below);
    }
}

#[test]
fn xuv_scales_as_inverse_square_distance() {
    let host = Host::new(iau()).unwrap();
    let f1 = host.f_xuv_erg_cm2_s(3.0 * GYR_S, AU_CGS).unwrap();
    let f01 = host.f_xuv_erg_cm2_s(3.0 * GYR_S, 0.1 * AU_CGS).unwrap();
    let f002 = host.f_xuv_erg_cm2_s(3.0 * GYR_S, 0.02 * AU_CGS).unwrap();
    assert_relative_eq!(f01 / f1, 100.0, max_relative = 1e-12);
    assert_relative_eq!(f002 / f1, 2500.0, max_relative = 1e-12);
}

#[test]
fn cr16_lineage_euv_law() {
    // log10 L_EUV = 29.12 − 1.24 log10(t/Gyr): 46.9 erg cm⁻² s⁻¹ at 1 AU and 1 Gyr
    // (docs/physics-params.md §4), no saturation (so t = 0 is out of its domain).
    let host = Host::new(HostParams {
        xuv: XuvLaw::cr16_lineage(),
        ..iau()
    })
    .unwrap();
    assert_relative_eq!(
        host.f_xuv_erg_cm2_s(GYR_S, AU_CGS).unwrap(),
        46.9,
        max_relative = 1e-3
    );
    let r = host.f_xuv_erg_cm2_s(0.1 * GYR_S, AU_CGS).unwrap()
        / host.f_xuv_erg_cm2_s(GYR_S, AU_CGS).unwrap();
    assert_relative_eq!(r, 10f64.powf(1.24), max_relative = 1e-12);
    assert!(matches!(
        host.f_xuv_erg_cm2_s(0.0, AU_CGS),
        Err(HostError::AgeOutOfDomain { .. })
    ));
}

#[test]
fn flux_and_equivalent_orbit() {
    let host = Host::new(iau()).unwrap();
    // 1 AU around L☉ is 1 F⊕; 100 F⊕ is the 0.1 AU orbit; 2500 F⊕ is 0.02 AU (FMB07 orbits).
    let s = host
        .orbit_state(Orbit::SemiMajorAxisAu(1.0), GYR_S)
        .unwrap();
    assert_relative_eq!(s.flux_fearth, 1.0, max_relative = 1e-14);
    for (f, a_au) in [(100.0, 0.1), (2500.0, 0.02)] {
        let s = host.orbit_state(Orbit::FluxFearth(f), GYR_S).unwrap();
        assert_relative_eq!(s.a_cm, a_au * AU_CGS, max_relative = 1e-12);
        let direct = host.f_xuv_erg_cm2_s(GYR_S, a_au * AU_CGS).unwrap();
        assert_relative_eq!(s.f_xuv_erg_cm2_s, direct, max_relative = 1e-12);
    }
}

#[test]
fn non_solar_host_scaling() {
    // A 2 L☉ host: with XUV ∝ L_bol the XUV/bolometric ratio is the Sun's, so a planet at a
    // given bolometric flux gets the same XUV as around the Sun; with `Solar` scaling the
    // planet sits √2 farther out and gets half of it.
    let mk = |scaling| {
        Host::new(HostParams {
            luminosity: LuminosityHistory::Constant { l_bol_lsun: 2.0 },
            xuv_scaling: scaling,
            ..iau()
        })
        .unwrap()
    };
    let sun = Host::new(iau())
        .unwrap()
        .orbit_state(Orbit::FluxFearth(100.0), GYR_S)
        .unwrap();
    let with = mk(XuvScaling::WithBolometric)
        .orbit_state(Orbit::FluxFearth(100.0), GYR_S)
        .unwrap();
    let solar = mk(XuvScaling::Solar)
        .orbit_state(Orbit::FluxFearth(100.0), GYR_S)
        .unwrap();
    assert_relative_eq!(with.a_cm, 0.1 * 2f64.sqrt() * AU_CGS, max_relative = 1e-12);
    assert_relative_eq!(
        with.f_xuv_erg_cm2_s,
        sun.f_xuv_erg_cm2_s,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        solar.f_xuv_erg_cm2_s,
        0.5 * sun.f_xuv_erg_cm2_s,
        max_relative = 1e-12
    );
}

#[test]
fn power_law_luminosity() {
    let host = Host::new(HostParams {
        luminosity: LuminosityHistory::PowerLaw {
            l_ref_lsun: 1.0,
            age_ref_gyr: 4.56,
            exponent: -0.5,
        },
        ..iau()
    })
    .unwrap();
    assert_relative_eq!(
        host.l_bol_erg_s(4.56 * GYR_S).unwrap(),
        L_SUN_CGS,
        max_relative = 1e-14
    );
    assert_relative_eq!(
        host.l_bol_erg_s(4.56 * GYR_S / 4.0).unwrap(),
        2.0 * L_SUN_CGS,
        max_relative = 1e-12
    );
    assert!(matches!(
        host.l_bol_erg_s(0.0),
        Err(HostError::AgeOutOfDomain { .. })
    ));
}

#[test]
fn bad_host_input_is_a_typed_error() {
    let host = Host::new(iau()).unwrap();
    for (what, r) in [
        ("a_cm", host.f_xuv_erg_cm2_s(GYR_S, 0.0)),
        ("a_cm", host.f_xuv_erg_cm2_s(GYR_S, -1.0)),
        ("age_s", host.f_xuv_erg_cm2_s(f64::NAN, AU_CGS)),
        ("age_s", host.f_xuv_erg_cm2_s(-1.0, AU_CGS)),
        ("flux_erg_cm2_s", host.equivalent_orbit_cm(GYR_S, 0.0)),
    ] {
        match r {
            Err(HostError::InvalidInput { what: w, .. }) => assert_eq!(w, what),
            other => panic!("expected InvalidInput({what}), got {other:?}"),
        }
    }
    assert!(matches!(
        host.orbit_state(Orbit::FluxFearth(-3.0), GYR_S),
        Err(HostError::InvalidInput {
            what: "flux_fearth",
            ..
        })
    ));
    assert!(matches!(
        host.orbit_state(Orbit::SemiMajorAxisAu(f64::NAN), GYR_S),
        Err(HostError::InvalidInput { what: "a_au", .. })
    ));
    assert!(matches!(
        Host::new(HostParams {
            mass_msun: 0.0,
            ..iau()
        }),
        Err(HostError::InvalidInput {
            what: "mass_msun",
            ..
        })
    ));
}

#[test]
fn host_params_round_trip_through_toml() {
    for p in [
        HostParams::default(),
        HostParams {
            xuv: XuvLaw::cr16_lineage(),
            luminosity: LuminosityHistory::PowerLaw {
                l_ref_lsun: 1.0,
                age_ref_gyr: 4.56,
                exponent: 0.1,
            },
            xuv_scaling: XuvScaling::Solar,
            mass_msun: 1.071,
            sun: kelvin_planet::SunUnit::Sun5800K,
        },
    ] {
        let s = toml::to_string(&p).unwrap();
        let q: HostParams = toml::from_str(&s).unwrap();
        assert_eq!(p, q, "{s}");
    }
}
