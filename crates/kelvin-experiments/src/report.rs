//! What every experiment writes: stop-reason counts, the failures, CSV cells, the track
//! table of the recorded runs, the summary type and the files themselves.

use crate::common::recorded::Track as Recorded;
use crate::common::sampled::{Fate, Track as Sampled};
use crate::common::ReproduceError;
use std::fmt::Write as _;
use std::path::Path;

/// Outcome of an experiment: its summary text (markdown) and the files written.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Markdown summary.
    pub markdown: String,
    /// Runs made.
    pub runs: usize,
    /// Stop-reason counts.
    pub stops: String,
}

/// Counts of stop labels by their kind (the text before the first ':'), in first-seen order:
/// the one stop count of every experiment's summary.
pub fn count_labels<'a>(labels: impl IntoIterator<Item = &'a str>) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for l in labels {
        let key = l.split(':').next().unwrap_or("").to_string();
        match out.iter_mut().find(|(k, _)| *k == key) {
            Some((_, n)) => *n += 1,
            None => out.push((key, 1)),
        }
    }
    out
}

/// `stop reason: count` lines of a set of tracks.
pub fn stop_counts_text(tracks: &[&Sampled]) -> String {
    let mut t = String::new();
    for (k, n) in count_labels(tracks.iter().map(|t| t.stop.as_str())) {
        let _ = writeln!(t, "  {k}: {n}");
    }
    t
}

/// The tracks that ended for a reason other than a physical one, one line each.
pub fn failures_text(tracks: &[&Sampled]) -> String {
    let mut t = String::new();
    for tr in tracks.iter().filter(|t| !t.fate.is_physical()) {
        let _ = writeln!(
            t,
            "  M0 = {:.4} M_earth, f_env0 = {:.5}: {} at {:.4e} Gyr",
            tr.mass0_mearth, tr.f_env0, tr.stop, tr.stop_age_gyr
        );
    }
    t
}

/// Fate counts of `tracks` as `kept 12, stripped 3, …`.
pub fn fate_counts(tracks: &[&Sampled]) -> String {
    let mut v: Vec<(Fate, usize)> = Vec::new();
    for t in tracks {
        match v.iter_mut().find(|(f, _)| *f == t.fate) {
            Some((_, n)) => *n += 1,
            None => v.push((t.fate, 1)),
        }
    }
    v.sort();
    v.iter()
        .map(|(f, n)| format!("{} {n}", f.label()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Stop counts of recorded runs on one line: `max_age: 7, envelope_stripped: 2`.
pub(crate) fn stop_counts_line(tracks: &[&Recorded]) -> String {
    count_labels(tracks.iter().map(|t| t.stop.as_str()))
        .iter()
        .map(|(k, n)| format!("{k}: {n}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One line per run that stopped other than at its final age or as a stripped core.
pub(crate) fn stop_details(tracks: &[&Recorded]) -> String {
    let mut s = String::new();
    for t in tracks {
        if t.stop != "max_age" && t.stop != "envelope_stripped" {
            let d: String = t.stop_detail.chars().take(300).collect();
            let age = t.last().map_or(f64::NAN, |p| p.age_yr);
            let _ = writeln!(
                s,
                "- `{}` at {:.4e} yr: {}",
                t.label,
                age,
                d.replace('\n', " ")
            );
        }
    }
    if s.is_empty() {
        s.push_str("- none\n");
    }
    s
}

/// Every model of recorded runs, one CSV row each.
pub(crate) fn track_csv(tracks: &[&Recorded]) -> String {
    let mut csv = String::from(
        "run,age_yr,mass_mearth,f_env,radius_rearth,core_radius_rearth,mdot_g_s,mass_lost_g,escape_regime\n",
    );
    for t in tracks {
        for p in &t.points {
            let _ = writeln!(
                csv,
                "{},{:.6e},{:.10},{:.6e},{:.6},{:.6},{:.4e},{:.6e},{}",
                t.label,
                p.age_yr,
                p.mass_mearth,
                p.f_env,
                p.radius_rearth,
                p.core_radius_rearth,
                p.mdot_g_s,
                p.mass_lost_g,
                p.regime
            );
        }
    }
    csv
}

/// A relative difference as a signed percentage (`–` when not finite).
pub(crate) fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:+.1} %", 100.0 * x)
    } else {
        "–".into()
    }
}

/// A CSV cell of an optional number.
pub(crate) fn num(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v}"),
        _ => String::new(),
    }
}

/// Writes `text` to `out/name` (atomically).
pub(crate) fn write(out: &Path, name: &str, text: &str) -> Result<(), ReproduceError> {
    kelvin::io::write_atomic(&out.join(name), text)?;
    Ok(())
}

/// Draws `fig` as `out/stem.{svg,png}`.
pub(crate) fn figure(
    fig: &kelvin_plot::LineFigure,
    out: &Path,
    stem: &str,
) -> Result<(), ReproduceError> {
    kelvin_plot::plot_lines(fig, &out.join(stem))?;
    Ok(())
}
