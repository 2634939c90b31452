//! `driveline campbell`: natural frequencies against engine speed, order lines, critical speeds.

use super::plot::{Line, write_svg};
use driveline::assembly::Assembly;
use driveline::frequency::{FrequencyError, critical_speeds};
use driveline::laws::Configuration;
use driveline::modal::{self, RIGID_BODY_HZ};
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Model file (TOML or .json); the embedded compact FWD car when omitted.
    model: Option<PathBuf>,
    /// Engine orders, comma-separated (e.g. `1,2,4`; half orders allowed).
    #[arg(long, default_value = "1,2,4")]
    orders: String,
    /// Highest engine speed, rpm.
    #[arg(long)]
    rpm_max: f64,
    /// Lowest engine speed of the critical-speed list, rpm.
    #[arg(long, default_value_t = 0.0)]
    rpm_min: f64,
    /// Non-default states, e.g. `clutch=drive2,gear3=open`.
    #[arg(long, default_value = "")]
    configuration: String,
    /// Print one JSON object: `{"model", "configuration", "orders", "rpm_max",
    /// "natural_frequencies_hz", "critical_speeds": [{"mode", "frequency_hz", "order", "rpm"}]}`.
    #[arg(long)]
    json: bool,
    /// Write the Campbell diagram (SVG): natural frequencies, order lines, critical speeds.
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let model = super::load_model(args.model.as_ref())?;
    let assembly = Assembly::new(&model)?;
    let configuration = Configuration::parse(&assembly, &args.configuration)?;
    let orders = args
        .orders
        .split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| FrequencyError::BadList {
                    field: "--orders".into(),
                    text: t.trim().to_string(),
                    reason: "not a number".into(),
                })
        })
        .collect::<Result<Vec<f64>, _>>()?;
    // Check the orders and speeds before the eigen solution.
    critical_speeds(&[], &orders, args.rpm_min, args.rpm_max)?;
    let top_hz = orders.iter().fold(0.0f64, |a, &k| a.max(k)) * args.rpm_max / 60.0;
    let modes = modal::solve(&assembly, &configuration, None)?;
    let hz = modes.frequencies_hz();
    let list = critical_speeds(&hz, &orders, args.rpm_min, args.rpm_max)?;
    let shown: Vec<(usize, f64)> = hz
        .iter()
        .copied()
        .enumerate()
        .filter(|&(_, f)| f >= RIGID_BODY_HZ && f <= 1.2 * top_hz)
        .collect();
    if let Some(path) = &args.plot {
        let mut lines: Vec<Line> = shown
            .iter()
            .map(|&(i, f)| Line {
                label: format!("mode {i}: {f:.1} Hz"),
                points: vec![(0.0, f), (args.rpm_max, f)],
                thin: false,
            })
            .collect();
        lines.extend(orders.iter().map(|&k| Line {
            label: String::new(),
            points: vec![(0.0, 0.0), (args.rpm_max, k * args.rpm_max / 60.0)],
            thin: true,
        }));
        let marks: Vec<(f64, f64)> = list.iter().map(|c| (c.rpm, c.frequency_hz)).collect();
        let text: Vec<String> = orders.iter().map(|k| format!("{k}")).collect();
        write_svg(
            path,
            &format!(
                "{}: Campbell diagram, orders {}",
                model.name,
                text.join(", ")
            ),
            "engine speed [rpm]",
            "frequency [Hz]",
            &lines,
            &marks,
        )?;
    }
    if args.json {
        let out = json!({
            "model": model.name,
            "configuration": configuration.describe(&assembly),
            "orders": orders,
            "rpm_max": args.rpm_max,
            "natural_frequencies_hz": hz,
            "critical_speeds": list.iter().map(|c| json!({
                "mode": c.mode, "frequency_hz": c.frequency_hz, "order": c.order, "rpm": c.rpm,
            })).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{}: natural frequencies up to {:.1} Hz (top order at {} rpm)",
        model.name,
        1.2 * top_hz,
        args.rpm_max
    );
    for &(i, f) in &shown {
        println!("  mode {i:>3}  {f:>10.3} Hz");
    }
    println!("critical speeds (rpm = 60 f / k):");
    println!(
        "  {:>10}  {:>6}  {:>5}  {:>12}",
        "rpm", "order", "mode", "frequency Hz"
    );
    for c in &list {
        println!(
            "  {:>10.1}  {:>6}  {:>5}  {:>12.3}",
            c.rpm, c.order, c.mode, c.frequency_hz
        );
    }
    Ok(())
}
