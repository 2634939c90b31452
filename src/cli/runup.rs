//! `driveline runup`: engine-order response against engine speed (paper figs. 13-16).

use super::plot::{Line, write_svg};
use anyhow::Context;
use driveline::assembly::Assembly;
use driveline::frequency::runup::{Runup, RunupResult, RunupSpec};
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Model file (TOML or .json); the embedded compact FWD car when omitted.
    model: Option<PathBuf>,
    /// Run-up spec file (`format = "driveline-runup/1"`, TOML; see examples/runup_test_rig.toml).
    #[arg(long)]
    spec: PathBuf,
    /// Write the CSV here: `rpm`, then `<node>.order_<k>` [rad/s] for each output node and
    /// order, `<node>.rss` (root sum of squares of the orders) and `<node>.sum` (sum of the
    /// orders: upper bound of the peak), then `<node>.order_<k>.phase` [rad].
    #[arg(long)]
    output: Option<PathBuf>,
    /// Print the result as one JSON object.
    #[arg(long)]
    json: bool,
    /// Write an SVG plot of the total (RSS) speed amplitude against engine speed, one line per
    /// output node.
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let model = super::load_model(args.model.as_ref())?;
    let assembly = Assembly::new(&model)?;
    let spec = RunupSpec::from_path(&args.spec)?;
    let result = Runup::new(&assembly, &spec)
        .and_then(|mut r| r.sweep())
        .with_context(|| format!("run-up {}", args.spec.display()))?;
    if let Some(path) = &args.output {
        std::fs::write(path, csv(&result))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        let orders: Vec<String> = result.orders.iter().map(|k| format!("{k}")).collect();
        let lines: Vec<Line> = result
            .nodes
            .iter()
            .zip(&result.rss)
            .map(|(n, rss)| Line {
                label: n.clone(),
                points: result
                    .rpm
                    .iter()
                    .copied()
                    .zip(rss.iter().copied())
                    .collect(),
                thin: false,
            })
            .collect();
        write_svg(
            path,
            &format!(
                "{}: run-up, orders {} (RSS total)",
                model.name,
                orders.join(", ")
            ),
            "engine speed [rpm]",
            "angular velocity amplitude [rad/s]",
            &lines,
            &[],
        )?;
    }
    if args.json {
        let nodes: serde_json::Map<String, serde_json::Value> = result
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let orders: Vec<_> = result
                    .orders
                    .iter()
                    .enumerate()
                    .map(|(k, order)| {
                        json!({"order": order, "speed_amplitude": result.amplitude[i][k],
                               "phase_rad": result.phase[i][k]})
                    })
                    .collect();
                (
                    n.clone(),
                    json!({"orders": orders, "rss": result.rss[i], "sum": result.sum[i]}),
                )
            })
            .collect();
        let out = json!({
            "model": model.name,
            "configuration": spec.configuration,
            "totals": {"rss": "sqrt(sum of squared order amplitudes): amplitude of a sinusoid with the RMS of the multi-order signal",
                       "sum": "sum of order amplitudes: upper bound of the peak fluctuation"},
            "rpm": result.rpm,
            "orders": result.orders,
            "response": nodes,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else if args.output.is_none() {
        print!("{}", csv(&result));
    } else {
        println!(
            "{}: peak speed amplitude per order [rad/s] (at rpm)",
            model.name
        );
        for (i, n) in result.nodes.iter().enumerate() {
            let mut line = format!("{n:>24}");
            for (k, order) in result.orders.iter().enumerate() {
                let a = &result.amplitude[i][k];
                let p = (0..a.len())
                    .max_by(|&x, &y| a[x].total_cmp(&a[y]))
                    .unwrap_or(0);
                let _ = write!(
                    line,
                    "   order {order}: {:.4e} ({:.0})",
                    a[p], result.rpm[p]
                );
            }
            println!("{line}");
        }
    }
    Ok(())
}

fn csv(r: &RunupResult) -> String {
    let mut out = String::from("rpm");
    for n in &r.nodes {
        for k in &r.orders {
            let _ = write!(out, ",{n}.order_{k}");
        }
        let _ = write!(out, ",{n}.rss,{n}.sum");
    }
    for n in &r.nodes {
        for k in &r.orders {
            let _ = write!(out, ",{n}.order_{k}.phase");
        }
    }
    out.push('\n');
    for (s, rpm) in r.rpm.iter().enumerate() {
        let _ = write!(out, "{rpm}");
        for i in 0..r.nodes.len() {
            for k in 0..r.orders.len() {
                let _ = write!(out, ",{:.9e}", r.amplitude[i][k][s]);
            }
            let _ = write!(out, ",{:.9e},{:.9e}", r.rss[i][s], r.sum[i][s]);
        }
        for i in 0..r.nodes.len() {
            for k in 0..r.orders.len() {
                let _ = write!(out, ",{:.6}", r.phase[i][k][s]);
            }
        }
        out.push('\n');
    }
    out
}
