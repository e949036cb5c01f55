//! CR16 Table 1 (gas giants with 50/50 ice–rock cores, L_core = 0, no mass loss): the
//! reference reader, a handful of cells against the paper, and the stand-in core of the
//! coreless planets.
//!
//! Tolerance of the cells: 5 % per cell. CR16 §3.1 quote their own agreement with Fortney et
//! al. (2007) as "within 3 % by 1 Gyr, better than 7 % everywhere"; the 50/50 core radius
//! relation CR16 used is not printed (kelvin takes Fortney, Marley & Barnes 2007's relation,
//! an unconfirmed choice), and kelvin's radii of Jupiters with a 10 M⊕ core come out
//! 2–3 % above the paper's at 0.045 and 1 AU (docs/validation.md, "Table 1").
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin::config::Config;
use kelvin::physics::SharedTables;
use kelvin_experiments::table1::{read_table1, run_track, Table1Track, CORELESS_CORE_MEARTH};

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("kelvin-table1-{}-{name}", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

fn reference() -> std::path::PathBuf {
    std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../reference/table1_jovian_radii.csv"
    ))
}

/// The paper's radius of one cell.
fn paper(age_gyr: f64, a_au: f64, core: f64, mass_mjup: f64) -> f64 {
    read_table1(&reference())
        .unwrap()
        .into_iter()
        .find(|c| {
            c.age_gyr == age_gyr
                && c.a_au == a_au
                && c.core_mass_mearth == core
                && c.mass_mjup == mass_mjup
        })
        .unwrap()
        .radius_rearth
}

#[test]
fn the_project_copy_of_table1_has_the_papers_720_cells() {
    let cells = read_table1(&reference()).unwrap();
    // 3 ages × 4 orbits × 5 core masses × 12 total masses.
    assert_eq!(cells.len(), 720);
    assert_eq!(
        cells.iter().filter(|c| c.radius_rearth.is_finite()).count(),
        576
    );
    assert_eq!(kelvin_experiments::table1::tracks_of(&cells).len(), 208);
}

#[test]
fn malformed_reference_files_name_the_line() {
    let h = "age_gyr,a_au,core_mass_mearth,mass_mjup,radius_rearth\n";
    let bad = write(
        "bad.csv",
        &format!("{h}0.3,0.02,10,1.0,13.8\n0.3,0.02,x,1.0,13.8\n"),
    );
    let e = read_table1(&bad).unwrap_err();
    assert!(
        matches!(
            e,
            kelvin_experiments::ReproduceError::Reference { line: 3, .. }
        ),
        "{e}"
    );
    let short = write("short.csv", &format!("{h}0.3,0.02,10,1.0\n"));
    assert!(read_table1(&short)
        .unwrap_err()
        .to_string()
        .contains("5 columns"));
    let negative = write("neg.csv", &format!("{h}0.3,-1,10,1.0,13.8\n"));
    assert!(read_table1(&negative)
        .unwrap_err()
        .to_string()
        .contains(":2:"));
    // A radius for a planet lighter than its core (25 M⊕ core in 0.0535 M_J = 17 M⊕).
    let heavy = write("heavy.csv", &format!("{h}0.3,0.02,25,0.0535,5.0\n"));
    assert!(read_table1(&heavy)
        .unwrap_err()
        .to_string()
        .contains("not lighter"));
    let head = write("head.csv", "a,b,c,d,e\n1,2,3,4,5\n");
    assert!(read_table1(&head)
        .unwrap_err()
        .to_string()
        .contains("header"));
    let missing = std::path::Path::new("/nonexistent/table1.csv");
    assert!(read_table1(missing)
        .unwrap_err()
        .to_string()
        .contains("/nonexistent/table1.csv"));
}

#[test]
fn jupiters_with_a_10_mearth_core_match_the_paper_within_5_percent() {
    let base = Config::default();
    let tables = SharedTables::load(&base).unwrap();
    let ages = [0.3, 1.0, 4.5];
    for a_au in [0.045, 1.0] {
        let t = Table1Track {
            a_au,
            core_mass_mearth: 10.0,
            mass_mjup: 1.0,
        };
        let r = run_track(&base, &tables, &t, &ages, CORELESS_CORE_MEARTH);
        for (i, &age) in ages.iter().enumerate() {
            let p = paper(age, a_au, 10.0, 1.0);
            let d = r.radii_rearth[i] / p - 1.0;
            assert!(
                d.abs() < 0.05,
                "{age} Gyr, {a_au} AU: kelvin {} vs paper {p} R_earth ({:+.2} %), stop {}",
                r.radii_rearth[i],
                100.0 * d,
                r.stop
            );
        }
    }
}

#[test]
fn coreless_radius_does_not_depend_on_the_stand_in_core() {
    // 1 M_J at 0.045 AU, 4.5 Gyr: the stand-in core and three times it (the 50/50 radius
    // relation is defined from 0.01 M⊕ up) give radii within 0.2 %; both within 5 % of the
    // paper's coreless value.
    let base = Config::default();
    let tables = SharedTables::load(&base).unwrap();
    let t = Table1Track {
        a_au: 0.045,
        core_mass_mearth: 0.0,
        mass_mjup: 1.0,
    };
    let r1 = run_track(&base, &tables, &t, &[4.5], CORELESS_CORE_MEARTH);
    let r3 = run_track(&base, &tables, &t, &[4.5], 3.0 * CORELESS_CORE_MEARTH);
    let (a, b) = (r1.radii_rearth[0], r3.radii_rearth[0]);
    assert!((a / b - 1.0).abs() < 2e-3, "{a} vs {b} R_earth");
    let p = paper(4.5, 0.045, 0.0, 1.0);
    assert!((a / p - 1.0).abs() < 0.05, "kelvin {a} vs paper {p}");
}
