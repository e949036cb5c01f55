//! Writes `crates/kelvin-eos/data/scvh95/joint_grid.bin`: the joint H/He interpolant of the
//! SCvH tables `H_TAB_I.A` and `HE_TAB_I.A`, laid out ahead of time so that a process reads it
//! in place instead of parsing the tables and forming their node slopes at every start.
//!
//! `cargo run --release -p kelvin-eos --example write_scvh_joint_grid [PATH]`
//!
//! Run it after any change to how the joint grid is built (the test
//! `embedded_joint_grid_is_the_one_built_from_the_text_tables` says when).
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let path = std::env::args_os().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/scvh95/joint_grid.bin"),
        PathBuf::from,
    );
    let bytes = match kelvin_eos::scvh95::joint_grid_bytes() {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: building the joint grid: {e}");
            return ExitCode::FAILURE;
        }
    };
    // Whole or absent: a temporary file renamed into place.
    let tmp = path.with_extension("bin.tmp");
    if let Err(e) = std::fs::write(&tmp, &bytes).and_then(|()| std::fs::rename(&tmp, &path)) {
        let _ = std::fs::remove_file(&tmp);
        eprintln!("error: writing {}: {e}", path.display());
        return ExitCode::FAILURE;
    }
    println!("wrote {} ({} bytes)", path.display(), bytes.len());
    ExitCode::SUCCESS
}
