//! `kelvin::track`: a run in memory is the run the grid samples and the CLI writes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin::config::Config;
use kelvin::gridrun::Sampler;
use kelvin::physics::SharedTables;
use kelvin::run::{evolve_in_memory, history_values, HISTORY_COLUMNS};
use kelvin::track::evolve_track;
use kelvin_engine::HistoryRecorder;

fn config() -> Config {
    let mut cfg = Config::default();
    cfg.planet.mass_mearth = Some(5.0);
    cfg.planet.f_env = Some(0.02);
    cfg.planet.flux_fearth = Some(100.0);
    cfg.run.age_gyr = 0.5;
    cfg.run.mass_loss = false;
    cfg
}

/// Track::at gives Sampler::values_at's numbers bit for bit: ages between rows, on the first
/// row's age (0, where the weight is 1), on the last (the run's end) and past it (None).
#[test]
fn track_at_is_the_samplers_values_at() {
    let cfg = config();
    let tables = SharedTables::load(&cfg).unwrap();
    let ages = vec![0.0, 1.0e3, 3.3e6, 1.0e8, 4.99e8, 5.0e8, 6.0e8];
    let mut s = Sampler::new(ages.clone());
    let summary = evolve_in_memory(&cfg, &tables, &mut s).unwrap();
    let track = evolve_track(&cfg, &tables, None).unwrap();
    assert_eq!(track.summary().steps, summary.steps);
    let got = track.at(&ages);
    assert_eq!(got.len(), ages.len());
    for (i, g) in got.iter().enumerate() {
        let want = s.values_at(i);
        match (g, &want) {
            (Some(g), Some(w)) => {
                assert_eq!(g.len(), w.len());
                for ((n, x), (m, y)) in g.iter().zip(w) {
                    assert_eq!(n, m);
                    assert_eq!(x.to_bits(), y.to_bits(), "{n} at {} yr", ages[i]);
                }
            }
            (None, None) => {}
            _ => panic!(
                "age {}: track {:?}, sampler {:?}",
                ages[i],
                g.is_some(),
                want.is_some()
            ),
        }
    }
    assert!(got[6].is_none(), "6e8 yr is past the run's end");
    assert!(got[5].is_some(), "the run's end is reached");
}

/// The columns hold each row's history values (the CSV's cells), in HISTORY_COLUMNS order.
#[test]
fn track_columns_are_the_rows_history_values() {
    let cfg = config();
    let tables = SharedTables::load(&cfg).unwrap();
    let mut rec = HistoryRecorder::default();
    evolve_in_memory(&cfg, &tables, &mut rec).unwrap();
    let track = evolve_track(&cfg, &tables, None).unwrap();
    assert_eq!(track.names(), HISTORY_COLUMNS);
    assert_eq!(track.len(), rec.rows.len());
    for (i, row) in rec.rows.iter().enumerate() {
        for (n, v) in history_values(row) {
            let c = track.column(n).expect(n);
            assert_eq!(c[i].to_bits(), v.to_bits(), "{n} row {i}");
        }
    }
    assert!(track.column("escape_regime").is_none());
    assert!(track.column("no_such_column").is_none());
    assert_eq!(track.stop().label(), "max_age");
    assert_eq!(track.column("star_age").unwrap().last(), Some(&5.0e8));
}
