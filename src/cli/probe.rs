//! `driveline probe`: the signal an inductive probe would give for a simulated shaft.

use super::table::{self, Quantity, Table};
use anyhow::{Context, Result};
use driveline::signal::{ProbeOptions, probe_signal};
use std::path::PathBuf;

/// Synthetic toothed-wheel probe signal v = a sin(Z theta) + noise from a simulated speed or
/// angle history (e.g. a `<node>.speed` column of `driveline transient`).
///
/// Reads a CSV with a header line, a time column [s] and the given column (a speed in rad/s,
/// integrated to the angle from 0, or an angle in rad); writes `time,voltage` (s, V) sampled at
/// the given rate over the span of the input.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// CSV file with the simulated history.
    pub input: PathBuf,
    /// Column of the speed [rad/s] or angle [rad].
    #[arg(long)]
    pub column: String,
    /// Column of the time [s].
    #[arg(long, default_value = "time")]
    pub time_column: String,
    /// What the column holds (auto: an angle if its name ends with "angle", else a speed).
    #[arg(long, value_enum, default_value_t = Quantity::Auto)]
    pub quantity: Quantity,
    /// Number of teeth of the wheel.
    #[arg(long)]
    pub teeth: usize,
    /// Sample rate of the output, Hz.
    #[arg(long)]
    pub sample_rate: f64,
    /// Carrier amplitude, V (at --reference-speed when given).
    #[arg(long, default_value_t = 1.0)]
    pub amplitude: f64,
    /// Make the amplitude proportional to speed, equal to --amplitude at this speed [rad/s]
    /// (a variable-reluctance sensor).
    #[arg(long)]
    pub reference_speed: Option<f64>,
    /// Standard deviation of the added Gaussian noise, V.
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// Seed of the noise generator.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output CSV file [default: standard output].
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Runs `driveline probe`.
pub fn run(args: Args) -> Result<()> {
    let table = Table::read(&args.input)?;
    let time = table.column(&args.time_column)?;
    let values = table.column(&args.column)?;
    let history = table::history(time, values, &args.column, args.quantity)?;
    let options = ProbeOptions {
        teeth: args.teeth,
        sample_rate: args.sample_rate,
        amplitude: args.amplitude,
        reference_speed: args.reference_speed,
        noise: args.noise,
        seed: args.seed,
    };
    let probe = probe_signal(&history, &options).context("probe")?;
    let header = ["time", "voltage"].map(String::from);
    table::write(
        args.output.as_ref(),
        &header,
        &[&probe.time, &probe.voltage],
    )
}
