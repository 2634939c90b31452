//! Command-line interface: one module per subcommand.

mod modal;
mod transient;

use anyhow::Context;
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
    /// Time response to a scenario: non-linear pseudo-modal or full-coordinate Newmark.
    Transient(transient::Args),
}

/// Runs the chosen subcommand.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Modal(args) => modal::run(args),
        Command::Transient(args) => transient::run(args),
    }
}

/// Loads the model file, or the embedded default model when no path is given.
fn load_model(path: Option<&PathBuf>) -> anyhow::Result<Model> {
    match path {
        Some(p) => Model::from_path(p).with_context(|| format!("loading model {}", p.display())),
        None => Ok(Model::default_model()),
    }
}
