//! Command-line interface: one module per subcommand.

mod campbell;
mod engine;
mod harmonic;
pub mod ias;
mod modal;
pub mod orders;
mod plot;
pub mod probe;
mod runup;
mod study;
mod table;
mod transient;

use driveline::model::Model;
use std::path::PathBuf;

/// Torsional dynamics of vehicle drivelines.
#[derive(clap::Parser)]
#[command(name = "driveline", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand)]
enum Command {
    /// Natural frequencies, mode shapes and energy distribution of one configuration.
    Modal(modal::Args),
    /// Instantaneous angular speed from a toothed-wheel probe signal.
    Ias(ias::Args),
    /// Order amplitudes of a speed history against rpm.
    Orders(orders::Args),
    /// Synthetic toothed-wheel probe signal from a simulated history.
    Probe(probe::Args),
    /// Time response to a scenario: non-linear pseudo-modal or full-coordinate Newmark.
    Transient(transient::Args),
    /// Steady-state speed response of every node to one harmonic torque.
    Harmonic(harmonic::Args),
    /// Engine-order response against engine speed (run-up), CSV/JSON and SVG plot.
    Runup(runup::Args),
    /// Natural frequencies against engine speed, order lines and critical speeds.
    Campbell(campbell::Args),
    /// Crank-angle-resolved torque of a reciprocating engine: pressures, torques, orders.
    Engine(engine::Args),
    /// A parameter study: variants of a model (grid or Latin hypercube) on every core, their
    /// metrics as CSV.
    Study(study::Args),
}

/// Runs the chosen subcommand.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Modal(args) => modal::run(args),
        Command::Ias(args) => ias::run(args),
        Command::Orders(args) => orders::run(args),
        Command::Probe(args) => probe::run(args),
        Command::Transient(args) => transient::run(args),
        Command::Harmonic(args) => harmonic::run(args),
        Command::Runup(args) => runup::run(args),
        Command::Campbell(args) => campbell::run(args),
        Command::Engine(args) => engine::run(args),
        Command::Study(args) => study::run(args),
    }
}

/// Loads the model file, or the embedded default model when no path is given.
fn load_model(path: Option<&PathBuf>) -> anyhow::Result<Model> {
    match path {
        // The error names the file.
        Some(p) => Ok(Model::from_path(p)?),
        None => Ok(Model::default_model()),
    }
}
