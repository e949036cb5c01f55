//! Diagnostic: one track with the CR16 physics, printing the history (dt, Ṁ, R, L).
//! Usage: track_diag M_mearth f_env flux_fearth|a_au:X [mass_loss 0/1] [max_age_yr]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    missing_docs
)]
use kelvin_engine::adapters::Cr16Tables;
use kelvin_engine::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let m: f64 = args.get(1).map_or(5.0, |s| s.parse().unwrap());
    let f: f64 = args.get(2).map_or(0.02, |s| s.parse().unwrap());
    let where_ = args.get(3).cloned().unwrap_or_else(|| "a_au:0.1".into());
    let ml = args.get(4).is_none_or(|s| s == "1");
    let age: f64 = args.get(5).map_or(1e10, |s| s.parse().unwrap());
    let ice = args.get(6).is_some_and(|s| s == "ice");
    let (a_au, flux) = if let Some(x) = where_.strip_prefix("a_au:") {
        (Some(x.parse().unwrap()), None)
    } else {
        (None, Some(where_.parse().unwrap()))
    };
    let spec = PlanetSpec {
        a_au,
        flux_fearth: flux,
        mass_loss: ml,
        max_age_yr: age,
        core_kind: if ice {
            CoreKind::IceRock
        } else {
            CoreKind::Rocky
        },
        ..PlanetSpec::with_total_mass(m, f)
    };
    let tables = Cr16Tables::load().unwrap();
    let phys = tables.physics_for(&spec).unwrap();
    let mut controls = Controls::default();
    if let Ok(v) = std::env::var("KZ") {
        controls.num_zones = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("FINE") {
        let f: f64 = v.parse().unwrap();
        controls.dt_target_dln_t /= f;
        controls.dt_target_dln_r /= f;
        controls.dt_target_dl /= f;
        controls.dt_target_dm_env /= f;
        controls.dt_max_age_fraction /= f;
    }
    let mut rec = HistoryRecorder::default();
    let t = std::time::Instant::now();
    let s = evolve(&spec, &phys, &controls, &mut rec);
    let every: usize = std::env::var("EVERY")
        .ok()
        .map_or(20, |v| v.parse().unwrap());
    for r in rec.rows.iter() {
        if r.model_number % every == 0 || r.num_retries > 0 {
            println!(
                "{:5} age {:.4e} dt {:.3e} R {:.4} Rb {:.4} L {:.3e} fenv {:.5e} mdot {:.3e} it {} re {} n {} sb {:.3}",
                r.model_number, r.star_age, r.dt, r.radius_rearth, r.boundary_radius_rearth, r.l_int_erg_s,
                r.f_env, r.mdot_g_s, r.num_newton_iters, r.num_retries, r.num_zones, r.s_base_kb
            );
        }
    }
    if let Some(r) = rec.rows.last() {
        println!(
            "LAST {:5} age {:.4e} dt {:.3e} R {:.4} L {:.3e} fenv {:.5e} mdot {:.3e}",
            r.model_number, r.star_age, r.dt, r.radius_rearth, r.l_int_erg_s, r.f_env, r.mdot_g_s
        );
    }
    match s {
        Ok(s) => println!(
            "stop {:?} steps {} retries {} newton {} s0 {:.3} wall {:.3}",
            s.stop,
            s.steps,
            s.retries,
            s.newton_iterations,
            s.initial_entropy_kb,
            t.elapsed().as_secs_f64()
        ),
        Err(e) => println!("error {e}"),
    }
}
