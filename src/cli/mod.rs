//! Command-line interface: one module per subcommand.

mod modal;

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
}

/// Runs the chosen subcommand.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Modal(args) => modal::run(args),
    }
}

/// Loads the model file, or the embedded default model when no path is given.
fn load_model(path: Option<&PathBuf>) -> anyhow::Result<Model> {
    match path {
        Some(p) => Model::from_path(p).with_context(|| format!("loading model {}", p.display())),
        None => Ok(Model::default_model()),
    }
}
