//! CR16 Table 4: refit the quadratic model of log10(R_p − R_core) (CR16 §4.1, eq. 5) to
//! kelvin's own radii over the paper's validity range, and compare the coefficients; the
//! model, its reading of the paper's table and the least-squares fit are in [`fit`].

pub mod fit;

use crate::common::{out_dir, par_map, ReproduceError};
use crate::reference::ReferenceSource;
use crate::report::write;
use fit::{
    comparison_markdown, fit, parse_table4, predict_radius_rearth, CoreKindForFit, FitResult,
    FitSample, Table4,
};
use kelvin::config::{Config, CoreChoice};
use kelvin::physics::SharedTables;
use kelvin::track::evolve_track;
use std::fmt::Write as _;
use std::path::Path;

/// The grid of the refit: inside CR16's validity range (1–20 M⊕, f_env 1e-4–0.2, 4–400 F⊕),
/// sampled at five ages between 0.1 and 10 Gyr.
pub const MASSES_MEARTH: [f64; 6] = [1.0, 2.0, 4.0, 8.0, 13.0, 20.0];
/// Envelope fractions of the refit grid.
pub const F_ENVS: [f64; 6] = [1e-4, 1e-3, 0.005, 0.02, 0.07, 0.2];
/// Fluxes of the refit grid [F⊕].
pub const FLUXES_FEARTH: [f64; 4] = [4.0, 20.0, 100.0, 400.0];
/// Sample ages [Gyr].
pub const AGES_GYR: [f64; 5] = [0.1, 0.3, 1.0, 3.0, 10.0];

/// Outcome of one core kind's refit.
pub struct Table4Outcome {
    /// Which core.
    pub core: CoreKindForFit,
    /// Tracks run.
    pub tracks: usize,
    /// Tracks that reached 10 Gyr.
    pub tracks_complete: usize,
    /// The fit to kelvin's radii.
    pub fit: FitResult,
    /// Markdown table, paper vs kelvin.
    pub markdown: String,
}

/// One Table 4 track: (M_p [M⊕], f_env, flux [F⊕], its core radius [R⊕], radius at each of
/// `AGES_GYR` [R⊕]).
type Table4Track = (f64, f64, f64, Option<f64>, Vec<Option<f64>>);

/// Runs the grid for one core kind and refits; writes `DIR/table4_<core>.{csv,md}` and a
/// figure of kelvin's radii against the paper's fit.
pub fn reproduce_table4(
    core: CoreChoice,
    reference: &ReferenceSource,
    base: &Config,
    out: &Path,
    jobs: usize,
    progress: bool,
) -> Result<Table4Outcome, ReproduceError> {
    let ref_label = reference.label();
    let (kind, paper, label) = paper_table(reference, core)?;
    let tables = SharedTables::load(base)?;
    let mut planets = Vec::new();
    for &m in &MASSES_MEARTH {
        for &f in &F_ENVS {
            for &s in &FLUXES_FEARTH {
                planets.push((m, f, s));
            }
        }
    }
    let tracks: Vec<Table4Track> = par_map(&planets, jobs, progress, |&(m, f, s)| {
        run_planet(base, &tables, core, m, f, s)
    })?;
    let t = tabulate(&tracks, &paper, kind);
    let complete = tracks
        .iter()
        .filter(|t| t.4.last().is_some_and(|r| r.is_some()))
        .count();
    let result = fit(&t.samples).map_err(|e| ReproduceError::Reference {
        path: ref_label.clone(),
        line: 0,
        reason: format!("refit failed: {e}"),
    })?;
    let md = comparison_markdown(&result, &paper);
    out_dir(out)?;
    write(out, &format!("table4_{label}.csv"), &t.csv)?;
    write(out, &format!("table4_{label}.md"), &md)?;
    if !t.points.is_empty() {
        let mut fig = kelvin_plot::ComparisonFigure::new(
            format!("CR16 Table 4 fit ({label}) vs kelvin radii"),
            "R_p [R⊕]",
            kelvin_plot::Scale::Log10,
            kelvin_plot::AxisSpec::log10("M_p [M⊕]"),
            t.points,
        );
        fig.reference_name = "paper's fit".into();
        kelvin_plot::plot_comparison(&fig, &out.join(format!("table4_{label}")))?;
    }
    Ok(Table4Outcome {
        core: kind,
        tracks: tracks.len(),
        tracks_complete: complete,
        fit: result,
        markdown: md,
    })
}

/// The paper's Table 4 for `core`: (its kind, its coefficients, its file label).
fn paper_table(
    reference: &ReferenceSource,
    core: CoreChoice,
) -> Result<(CoreKindForFit, Table4, &'static str), ReproduceError> {
    let ref_label = reference.label();
    let (paper_rocky, paper_icerock) =
        parse_table4(&reference.text()?, &ref_label).map_err(|e| ReproduceError::Reference {
            path: ref_label.clone(),
            line: 0,
            reason: e.to_string(),
        })?;
    Ok(match core {
        CoreChoice::Icerock => (CoreKindForFit::IceRock, paper_icerock, "icerock"),
        _ => (CoreKindForFit::Rocky, paper_rocky, "rocky"),
    })
}

/// Evolves one planet without mass loss to 10 Gyr ([`kelvin::track::evolve_track`]) and
/// reads its radius at each of [`AGES_GYR`] ([`kelvin::track::Track::at`]); `None` where
/// the run failed or did not reach the age.
fn run_planet(
    base: &Config,
    tables: &SharedTables,
    core: CoreChoice,
    m: f64,
    f: f64,
    s: f64,
) -> Table4Track {
    let mut cfg = base.clone();
    cfg.planet.mass_mearth = Some(m);
    cfg.planet.f_env = Some(f);
    cfg.planet.flux_fearth = Some(s);
    cfg.planet.a_au = None;
    cfg.planet.core = core;
    cfg.run.age_gyr = 10.0;
    cfg.run.mass_loss = false;
    let ages_yr: Vec<f64> = AGES_GYR.iter().map(|a| a * 1.0e9).collect();
    let radii = match evolve_track(&cfg, tables, None) {
        Ok(track) => track
            .at(&ages_yr)
            .into_iter()
            .map(|v| v.and_then(|v| v.iter().find(|(n, _)| *n == "radius_rearth").map(|x| x.1)))
            .collect(),
        Err(_) => vec![None; AGES_GYR.len()],
    };
    let r_core = kelvin::physics::core_radius_rearth(&cfg, (1.0 - f) * m).ok();
    (m, f, s, r_core, radii)
}

/// What the grid gives: `table4_<core>.csv`, the samples of the refit and the figure's
/// points.
struct Tabulated {
    csv: String,
    samples: Vec<FitSample>,
    points: Vec<kelvin_plot::ComparisonPoint>,
}

/// Every radius against the paper's fit at the same planet and age.
fn tabulate(tracks: &[Table4Track], paper: &Table4, kind: CoreKindForFit) -> Tabulated {
    let mut samples = Vec::new();
    let mut csv = String::from(
        "mass_mearth,f_env,flux_fearth,age_gyr,radius_kelvin_rearth,radius_paper_fit_rearth\n",
    );
    let mut points = Vec::new();
    for (m, f, s, r_core, radii) in tracks {
        for (age, r) in AGES_GYR.iter().zip(radii) {
            let fit_r = predict_radius_rearth(&paper.coefficients, kind, *m, *f, *s, *age);
            let _ = writeln!(csv, "{m},{f},{s},{age},{},{fit_r}", r.unwrap_or(f64::NAN));
            if let Some(r) = r {
                samples.push(FitSample {
                    mass_mearth: *m,
                    f_env: *f,
                    flux_fearth: *s,
                    age_gyr: *age,
                    radius_rearth: *r,
                    core: kind,
                    core_radius_rearth: *r_core,
                });
                points.push(kelvin_plot::ComparisonPoint {
                    group: format!("{age} Gyr"),
                    reference: fit_r,
                    model: *r,
                    x: *m,
                });
            }
        }
    }
    Tabulated {
        csv,
        samples,
        points,
    }
}
