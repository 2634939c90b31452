//! The `driveline` command-line tool.

mod cli;

use clap::{Parser, Subcommand};

/// Torsional dynamics of vehicle drivelines.
#[derive(Parser)]
#[command(name = "driveline", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Instantaneous angular speed from a toothed-wheel probe signal.
    Ias(cli::ias::Args),
    /// Order amplitudes of a speed history against rpm.
    Orders(cli::orders::Args),
    /// Synthetic toothed-wheel probe signal from a simulated history.
    Probe(cli::probe::Args),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().command {
        Command::Ias(args) => cli::ias::run(args),
        Command::Orders(args) => cli::orders::run(args),
        Command::Probe(args) => cli::probe::run(args),
    }
}
