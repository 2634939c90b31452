//! `driveline ias`: instantaneous angular speed from a toothed-wheel probe signal.

use super::table::{self, Table};
use anyhow::Result;
use driveline::signal::{IasOptions, demodulate};
use std::path::PathBuf;

/// Demodulates a toothed-wheel probe signal (Hilbert transform) into shaft angle and speed.
///
/// Reads a CSV with a header line, a time column [s, uniform] and the probe voltage; writes
/// `time,angle,speed,rpm` (s, rad, rad/s, rpm) on a uniform grid at about 4 x the pass-band width,
/// without the first and last edge periods (the carrier range and trim are reported on stderr).
/// The angle is the carrier phase / Z, known up to a whole tooth pitch.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// CSV file with the probe signal.
    pub signal: PathBuf,
    /// Number of teeth of the wheel.
    #[arg(long)]
    pub teeth: usize,
    /// Column of the probe voltage [default: the first column that is not the time column].
    #[arg(long)]
    pub column: Option<String>,
    /// Column of the time [s].
    #[arg(long, default_value = "time")]
    pub time_column: String,
    /// Speed range of the record, rpm, as MIN:MAX [default: estimated from the spectrum].
    #[arg(long, value_name = "MIN:MAX", value_parser = table::parse_range)]
    pub rpm_range: Option<(f64, f64)>,
    /// Bandwidth of the speed fluctuation to keep, Hz [default: 0.1 x the lowest tooth-passing
    /// frequency].
    #[arg(long)]
    pub bandwidth: Option<f64>,
    /// Carrier periods (at the lowest speed) removed at each end.
    #[arg(long, default_value_t = 40.0)]
    pub edge_periods: f64,
    /// Output CSV file [default: standard output].
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Runs `driveline ias`.
pub fn run(args: Args) -> Result<()> {
    let table = Table::read(&args.signal)?;
    let time = table.column(&args.time_column)?;
    let (name, voltage) = table.value_column(args.column.as_deref(), &args.time_column)?;
    let teeth = args.teeth as f64;
    let options = IasOptions {
        teeth: args.teeth,
        carrier_range: args
            .rpm_range
            .map(|(low, high)| (low * teeth / 60.0, high * teeth / 60.0)),
        bandwidth: args.bandwidth,
        edge_periods: args.edge_periods,
    };
    let ias = demodulate(time, voltage, &options)
        .map_err(|e| anyhow::anyhow!("{}: column '{name}': {e}", args.signal.display()))?;
    eprintln!(
        "ias: carrier {:.3} .. {:.3} Hz ({:.1} .. {:.1} rpm), bandwidth {:.3} Hz, {:.6} s trimmed at each end",
        ias.carrier_range.0,
        ias.carrier_range.1,
        ias.carrier_range.0 * 60.0 / teeth,
        ias.carrier_range.1 * 60.0 / teeth,
        ias.bandwidth,
        ias.trim
    );
    let header = ["time", "angle", "speed", "rpm"].map(String::from);
    table::write(
        args.output.as_ref(),
        &header,
        &[&ias.time, &ias.angle, &ias.speed, &ias.rpm],
    )
}
