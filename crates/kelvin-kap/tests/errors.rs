//! Bad input gives typed errors naming the argument, the table and the point.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{ln_rho_of, ln_t_of};
use kelvin_api::{Composition, KapError, Opacity};
use kelvin_kap::{Cr16Opacity, Cr16Options, Freedman08, Freedman14, FreedmanZScaling, OpalGs98};

fn all() -> Vec<Box<dyn Opacity>> {
    vec![
        Box::new(Cr16Opacity::new(Cr16Options::default()).unwrap()),
        Box::new(Freedman08::new(FreedmanZScaling::default()).unwrap()),
        Box::new(Freedman14::default()),
        Box::new(OpalGs98::new().unwrap()),
    ]
}

#[test]
fn nan_and_infinite_inputs_are_invalid_input_naming_the_argument() {
    let comp = Composition::cr16();
    for k in all() {
        for (lr, lt, what) in [
            (f64::NAN, 8.0, "ln_rho"),
            (-10.0, f64::NAN, "ln_t"),
            (f64::NEG_INFINITY, 8.0, "ln_rho"),
            (-10.0, f64::INFINITY, "ln_t"),
        ] {
            match k.kappa(&comp, lr, lt) {
                Err(KapError::InvalidInput { kap, what: w, .. }) => {
                    assert_eq!(kap, k.id());
                    assert_eq!(w, what);
                }
                other => panic!("{}: {other:?}", k.id()),
            }
        }
        let bad = Composition {
            x: f64::NAN,
            ..comp
        };
        assert!(matches!(
            k.kappa(&bad, -10.0, 8.0),
            Err(KapError::InvalidInput {
                what: "composition x",
                ..
            })
        ));
    }
}

#[test]
fn negative_or_zero_density_and_temperature_are_rejected() {
    let comp = Composition::cr16();
    let cr = Cr16Opacity::new(Cr16Options::default()).unwrap();
    let f08 = Freedman08::new(FreedmanZScaling::default()).unwrap();
    let opal = OpalGs98::new().unwrap();
    for (rho, t, what) in [
        (-1e-4, 2000.0, "rho"),
        (0.0, 2000.0, "rho"),
        (1e-4, -5.0, "t"),
    ] {
        for r in [
            cr.kappa_rho_t(&comp, rho, t),
            f08.kappa_rho_t(&comp, rho, t),
            opal.kappa_rho_t(&comp, rho, t),
        ] {
            match r {
                Err(KapError::InvalidInput { what: w, value, .. }) => {
                    assert_eq!(w, what);
                    assert!(value <= 0.0);
                }
                other => panic!("{other:?}"),
            }
        }
    }
}

#[test]
fn points_outside_every_table_are_out_of_domain_naming_the_table() {
    let comp = Composition::cr16();
    let cr = Cr16Opacity::new(Cr16Options::default()).unwrap();
    // (log R, log T, table named in the reason)
    for (r, t, table) in [
        (-8.5, 3.0, "lowT_Freedman11"), // below the lowest R at low T
        (-8.5, 5.0, "OPAL"),            // below the lowest R at high T
        (0.0, 1.85, "lowT_Freedman11"), // colder than 1.88
        (0.0, 8.8, "OPAL"),             // hotter than 8.70
        (0.8, 8.5, "OPAL"),             // next to the missing high-R corner
    ] {
        match cr.kappa(&comp, ln_rho_of(r, t), ln_t_of(t)) {
            Err(KapError::OutOfDomain {
                kap,
                log10_rho,
                log10_t,
                reason,
            }) => {
                assert_eq!(kap, "mesa_r7623");
                assert!(reason.contains(table), "{reason}");
                assert!((log10_t - t).abs() < 1e-9);
                assert!((log10_rho - (r + 3.0 * t - 18.0)).abs() < 1e-9);
            }
            other => panic!("({r}, {t}): {other:?}"),
        }
    }
    // The standalone tables have no extensions.
    let f08 = Freedman08::new(FreedmanZScaling::default()).unwrap();
    assert!(matches!(
        f08.kappa(&comp, ln_rho_of(9.5, 2.5), ln_t_of(2.5)),
        Err(KapError::OutOfDomain { .. })
    ));
    let opal = OpalGs98::new().unwrap();
    assert!(matches!(
        opal.kappa(&comp, ln_rho_of(2.0, 4.0), ln_t_of(4.0)),
        Err(KapError::OutOfDomain { .. })
    ));
}

#[test]
fn compositions_the_tables_cannot_serve_are_invalid_input() {
    let cr = Cr16Opacity::new(Cr16Options::default()).unwrap();
    let (lr, lt) = (ln_rho_of(0.0, 3.0), ln_t_of(3.0));
    // X outside the OPAL X = 0.70-0.80 tables: rejected at every T.
    let hhe = Composition {
        x: 0.75,
        y: 0.25,
        z: 0.0,
    };
    assert!(matches!(
        cr.kappa(&hhe, lr, lt),
        Err(KapError::InvalidInput { what, .. }) if what.contains("composition z")
    ));
    let x_low = Composition {
        x: 0.6,
        y: 0.37,
        z: 0.03,
    };
    assert!(matches!(
        cr.kappa(&x_low, lr, lt),
        Err(KapError::InvalidInput { what, .. }) if what.contains("composition x")
    ));
    // Z = 0 cannot be put in dex for the Freedman metallicity scaling.
    let f08 = Freedman08::new(FreedmanZScaling::Freedman14MesaLabels).unwrap();
    assert!(matches!(
        f08.kappa(&hhe, lr, lt),
        Err(KapError::InvalidInput { what, .. }) if what.contains("Z > 0")
    ));
    let unscaled = Freedman08::new(FreedmanZScaling::Unscaled).unwrap();
    assert!(unscaled.kappa(&hhe, lr, lt).is_ok());
}

#[test]
fn invalid_blend_options_are_rejected_at_construction() {
    for (lo, hi) in [(3.7, 3.88), (3.9, 3.85), (3.8, 4.6), (f64::NAN, 3.88)] {
        let r = Cr16Opacity::new(Cr16Options {
            blend_log10_t_lower: lo,
            blend_log10_t_upper: hi,
            ..Cr16Options::default()
        });
        assert!(
            matches!(r, Err(KapError::InvalidInput { .. })),
            "({lo}, {hi})"
        );
    }
    let r = Cr16Opacity::new(Cr16Options {
        cache_composition: Some(Composition {
            x: 0.9,
            y: 0.08,
            z: 0.02,
        }),
        ..Cr16Options::default()
    });
    assert!(matches!(r, Err(KapError::InvalidInput { .. })));
}
