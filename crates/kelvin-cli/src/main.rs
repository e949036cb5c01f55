//! `kelvin`: command-line front end of the kelvin planet-evolution code.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cmd_eos;
mod cmd_evolve;
mod cmd_grid;
mod cmd_massloss;
mod cmd_population;
mod cmd_reproduce;
mod cmd_table1;

/// kelvin — evolution of planets with H/He envelopes (Henyey solver; Chen & Rogers 2016).
#[derive(Parser)]
#[command(
    name = "kelvin",
    version,
    about = "kelvin: evolution of planets with H/He envelopes (Henyey solver; reproduces Chen & Rogers 2016)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print every equation-of-state quantity at one (P, T) or (ρ, T) point.
    Eos(cmd_eos::EosArgs),
    /// Evolve one planet and write its run directory (history, profiles, run.json).
    Evolve(cmd_evolve::EvolveArgs),
    /// Run a declared grid of planets in parallel (or merge shards: `kelvin grid merge`).
    Grid(cmd_grid::GridArgs),
    /// Reproduce one result of Chen & Rogers (2016): run it, compare, write CSV and figure.
    Reproduce(cmd_reproduce::ReproduceArgs),
    /// Print every configuration key with unit, default and meaning.
    Defaults,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Eos(a) => cmd_eos::run(&a),
        Command::Evolve(a) => cmd_evolve::run(&a),
        Command::Grid(a) => cmd_grid::run(&a),
        Command::Reproduce(a) => cmd_reproduce::run(&a),
        Command::Defaults => {
            print!("{}", kelvin::config::defaults_toml());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let top = e.to_string();
            eprintln!("error: {top}");
            let mut src = e.source();
            while let Some(s) = src {
                let text = s.to_string();
                if !top.contains(&text) {
                    eprintln!("  caused by: {text}");
                }
                src = s.source();
            }
            ExitCode::FAILURE
        }
    }
}
