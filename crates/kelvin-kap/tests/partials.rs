//! Analytic partials of every opacity against central finite differences (proptest over the
//! domain of each).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{ln_rho_of, ln_t_of};
use kelvin_api::{Composition, Opacity};
use kelvin_kap::{
    BlendShape, Cr16Opacity, Cr16Options, Freedman08, Freedman14, FreedmanZScaling, OpalGs98,
};
use proptest::prelude::*;
use std::sync::OnceLock;

/// FD step in ln ρ and ln T. The interpolants are C¹ with second derivatives that jump at
/// cell edges (|Δf''| ≲ 10³ per dex²); a central difference straddling an edge is then off by
/// ≲ h |Δf''| ~ 1e-5, and rounding adds ~1e-16 · 50 / h ~ 5e-8.
const H: f64 = 1e-7;
const TOL: f64 = 1e-4;

fn check(
    kap: &dyn Opacity,
    comp: &Composition,
    ln_rho: f64,
    ln_t: f64,
) -> Result<(), TestCaseError> {
    let s = kap.kappa(comp, ln_rho, ln_t).unwrap();
    let f = |a: f64, b: f64| kap.kappa(comp, a, b).unwrap().ln_kappa;
    let d_rho = (f(ln_rho + H, ln_t) - f(ln_rho - H, ln_t)) / (2.0 * H);
    let d_t = (f(ln_rho, ln_t + H) - f(ln_rho, ln_t - H)) / (2.0 * H);
    prop_assert!(
        (d_rho - s.d_ln_kappa_d_ln_rho).abs() <= TOL * (1.0 + s.d_ln_kappa_d_ln_rho.abs()),
        "{}: d/dln rho fd {d_rho} vs {} at ln rho {ln_rho}, ln T {ln_t}",
        kap.id(),
        s.d_ln_kappa_d_ln_rho
    );
    prop_assert!(
        (d_t - s.d_ln_kappa_d_ln_t).abs() <= TOL * (1.0 + s.d_ln_kappa_d_ln_t.abs()),
        "{}: d/dln T fd {d_t} vs {} at ln rho {ln_rho}, ln T {ln_t}",
        kap.id(),
        s.d_ln_kappa_d_ln_t
    );
    prop_assert!((0.0..=1.0).contains(&s.frac_lowt));
    Ok(())
}

fn cr16() -> &'static Cr16Opacity {
    static K: OnceLock<Cr16Opacity> = OnceLock::new();
    K.get_or_init(|| Cr16Opacity::new(Cr16Options::default()).unwrap())
}
fn cr16_old_linear() -> &'static Cr16Opacity {
    static K: OnceLock<Cr16Opacity> = OnceLock::new();
    K.get_or_init(|| {
        Cr16Opacity::new(Cr16Options {
            blend_log10_t_lower: 4.0,
            blend_log10_t_upper: 4.1,
            cache_composition: None,
            ..Cr16Options::default()
        })
        .unwrap()
    })
}
fn f08() -> &'static Freedman08 {
    static K: OnceLock<Freedman08> = OnceLock::new();
    K.get_or_init(|| Freedman08::new(FreedmanZScaling::default()).unwrap())
}
fn opal() -> &'static OpalGs98 {
    static K: OnceLock<OpalGs98> = OnceLock::new();
    K.get_or_init(|| OpalGs98::new().unwrap())
}

fn comp_in_opal() -> impl Strategy<Value = Composition> {
    (0.70f64..=0.80, 0.02f64..=0.04).prop_map(|(x, z)| Composition {
        x,
        y: 1.0 - x - z,
        z,
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn freedman08_partials(log_r in -7.999f64..8.999, log_t in 1.8801f64..4.4999, z in 0.005f64..0.06) {
        let comp = Composition { x: 0.72, y: 0.28 - z, z };
        check(f08(), &comp, ln_rho_of(log_r, log_t), ln_t_of(log_t))?;
    }

    #[test]
    fn opal_partials(log_r in -7.999f64..0.999, log_t in 3.7501f64..7.0, comp in comp_in_opal()) {
        check(opal(), &comp, ln_rho_of(log_r, log_t), ln_t_of(log_t))?;
    }

    #[test]
    fn cr16_partials_default(log_r in -7.999f64..12.0, log_t in 1.8801f64..7.0) {
        check(cr16(), &Composition::cr16(), ln_rho_of(log_r, log_t), ln_t_of(log_t))?;
    }

    #[test]
    fn cr16_partials_in_the_blend_and_extensions(log_r in -3.0f64..10.0, log_t in 3.75f64..4.6,
                                                 comp in comp_in_opal()) {
        check(cr16(), &comp, ln_rho_of(log_r, log_t), ln_t_of(log_t))?;
        check(cr16_old_linear(), &comp, ln_rho_of(log_r, log_t), ln_t_of(log_t))?;
    }

    #[test]
    fn freedman14_partials(log_t in 1.8808f64..3.6, log_p in 0.01f64..8.47) {
        // Avoid the documented 800 K coefficient switch (a step, not a slope).
        prop_assume!((log_t - 800f64.log10()).abs() > 1e-5);
        let comp = Composition::cr16();
        let kap = Freedman14::default();
        // rho from the ideal gas the trait uses: log P = log rho + log T + log(k/(mu m_u)).
        let shift = Freedman14::log10_p_ideal(&comp, 0.0, 0.0);
        let log_rho = log_p - log_t - shift;
        // Stay inside the strict domain after the FD step.
        prop_assume!(log_p > 0.001 && log_p < 8.476);
        check(&kap, &comp, log_rho * std::f64::consts::LN_10, ln_t_of(log_t))?;
    }
}

#[test]
fn linear_blend_shape_is_also_differentiated_correctly_inside_the_blend() {
    let k = Cr16Opacity::new(Cr16Options {
        blend_shape: BlendShape::Linear,
        ..Cr16Options::default()
    })
    .unwrap();
    for (r, t) in [(-4.0, 3.83), (0.2, 3.86), (3.0, 3.81)] {
        check(&k, &Composition::cr16(), ln_rho_of(r, t), ln_t_of(t)).unwrap();
    }
}
