//! `driveline orders`: order tracking of a speed (or angle) history.

use super::table::{self, Quantity, Table};
use anyhow::{Context, Result};
use driveline::signal::{OrderOptions, Window, order_track};
use serde::Serialize;
use std::path::PathBuf;

/// Window of each block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum WindowArg {
    /// Hann window (no leakage from a constant mean speed).
    Hann,
    /// No window.
    Rectangular,
}

/// Amplitude of engine orders of a speed history against the mean rpm of each block.
///
/// Reads a CSV with a header line, a time column [s] and a speed [rad/s] or angle [rad] column;
/// resamples it at uniform angle steps and takes the FFT of consecutive blocks of whole
/// revolutions. Writes CSV `time,rpm,order_<k>,...` (block middle in s, mean rpm, speed
/// amplitude of each order in rad/s: w0 + A sin(k theta) gives A), or with --json one object
/// {"column", "revolutions_per_block", "samples_per_revolution", "window", "time": [...],
/// "rpm": [...], "orders": [{"order": k, "amplitude": [...]}, ...]}.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// CSV file with the speed or angle history.
    pub input: PathBuf,
    /// Column to analyse [default: the first column that is not the time column].
    #[arg(long)]
    pub column: Option<String>,
    /// Column of the time [s].
    #[arg(long, default_value = "time")]
    pub time_column: String,
    /// What the column holds (auto: an angle if its name ends with "angle", else a speed).
    #[arg(long, value_enum, default_value_t = Quantity::Auto)]
    pub quantity: Quantity,
    /// Orders to report, comma-separated (multiples of 1 / revolutions-per-block).
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4")]
    pub orders: Vec<f64>,
    /// Revolutions per FFT block.
    #[arg(long, default_value_t = 8)]
    pub revolutions_per_block: usize,
    /// Angle samples per revolution (highest order: half of it).
    #[arg(long, default_value_t = 64)]
    pub samples_per_revolution: usize,
    /// Window of each block.
    #[arg(long, value_enum, default_value_t = WindowArg::Hann)]
    pub window: WindowArg,
    /// Print JSON instead of CSV.
    #[arg(long)]
    pub json: bool,
    /// Output file [default: standard output].
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

#[derive(Serialize)]
struct OrderJson {
    order: f64,
    amplitude: Vec<f64>,
}

#[derive(Serialize)]
struct OrdersJson<'a> {
    column: &'a str,
    revolutions_per_block: usize,
    samples_per_revolution: usize,
    window: &'static str,
    time: Vec<f64>,
    rpm: Vec<f64>,
    orders: Vec<OrderJson>,
}

/// Runs `driveline orders`.
pub fn run(args: Args) -> Result<()> {
    let table = Table::read(&args.input)?;
    let time = table.column(&args.time_column)?;
    let (name, values) = table.value_column(args.column.as_deref(), &args.time_column)?;
    let history = table::history(time, values, name, args.quantity)?;
    let window = match args.window {
        WindowArg::Hann => Window::Hann,
        WindowArg::Rectangular => Window::Rectangular,
    };
    let options = OrderOptions {
        orders: args.orders,
        samples_per_revolution: args.samples_per_revolution,
        revolutions_per_block: args.revolutions_per_block,
        window,
    };
    let spectrum = order_track(&history, &options)
        .with_context(|| format!("{}: column '{name}'", args.input.display()))?;
    let time: Vec<f64> = spectrum.blocks.iter().map(|b| b.time).collect();
    let rpm: Vec<f64> = spectrum.blocks.iter().map(|b| b.rpm).collect();
    let amplitudes: Vec<Vec<f64>> = (0..spectrum.orders.len())
        .map(|k| spectrum.blocks.iter().map(|b| b.amplitudes[k]).collect())
        .collect();
    if args.json {
        let json = OrdersJson {
            column: name,
            revolutions_per_block: options.revolutions_per_block,
            samples_per_revolution: options.samples_per_revolution,
            window: match window {
                Window::Hann => "hann",
                Window::Rectangular => "rectangular",
            },
            time,
            rpm,
            orders: spectrum
                .orders
                .iter()
                .zip(amplitudes)
                .map(|(&order, amplitude)| OrderJson { order, amplitude })
                .collect(),
        };
        let text = serde_json::to_string(&json).context("cannot encode JSON")? + "\n";
        table::emit(args.output.as_ref(), &text)
    } else {
        let mut header = vec!["time".to_string(), "rpm".to_string()];
        header.extend(spectrum.orders.iter().map(|k| format!("order_{k}")));
        let mut columns: Vec<&[f64]> = vec![&time, &rpm];
        columns.extend(amplitudes.iter().map(Vec::as_slice));
        table::write(args.output.as_ref(), &header, &columns)
    }
}
