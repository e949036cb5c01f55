//! The paper's results as commands: each runs its planets, compares with the published values
//! and writes a CSV, a summary and a figure.

pub mod fit;
pub mod massloss;
pub mod population;
pub mod table1;
pub mod table4;
pub mod tables;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

/// Maps `f` over `items` on a pool of `jobs` threads, in input order, with a progress bar
/// (done / total, ETA) when `progress` is set.
pub(crate) fn par_map<T: Sync, R: Send>(
    items: &[T],
    jobs: usize,
    progress: bool,
    f: impl Fn(&T) -> R + Sync + Send,
) -> Result<Vec<R>, tables::ReproduceError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| tables::ReproduceError::Pool(e.to_string()))?;
    let bar = progress.then(|| {
        let b = ProgressBar::new(items.len() as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {pos}/{len} runs, ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    });
    let out = pool.install(|| {
        items
            .par_iter()
            .map(|x| {
                let r = f(x);
                if let Some(b) = &bar {
                    b.inc(1);
                }
                r
            })
            .collect()
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    Ok(out)
}
