//! `driveline harmonic`: steady-state response to one harmonic torque.

use anyhow::Context;
use driveline::assembly::Assembly;
use driveline::frequency::{self, HarmonicOptions, Method, harmonic};
use driveline::io::parse_frequencies;
use driveline::laws::Configuration;
use serde_json::{Map, Value, json};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Model file (TOML or .json); the embedded compact FWD car when omitted.
    model: Option<PathBuf>,
    /// Node where the torque A cos(2 pi f t) acts (default: the model's input node).
    #[arg(long)]
    at: Option<String>,
    /// Torque amplitude A, N·m (N on a translation node).
    #[arg(long, allow_negative_numbers = true)]
    amplitude: f64,
    /// Frequencies in Hz: comma-separated (`5,10,20`) or a range `F1:F2:STEP`; each > 0.
    #[arg(long, allow_hyphen_values = true)]
    frequencies: String,
    /// Modal damping ratio on every elastic mode (rigid-body modes undamped), added to the
    /// elements' dampers.
    #[arg(long, default_value_t = 0.05)]
    modal_damping: f64,
    /// `modal` (superposition, full projected damping) or `direct` (complex LU per frequency).
    #[arg(long, default_value = "modal")]
    method: String,
    /// Modes kept by the modal method (default: all).
    #[arg(long)]
    modes: Option<usize>,
    /// Non-default states, e.g. `clutch=drive2,gear3=open`.
    #[arg(long, default_value = "")]
    configuration: String,
    /// Print `{"frequencies_hz": [...], "response": {NODE: {"speed_amplitude": [...],
    /// "phase_rad": [...]}}}` (every node; speed = amplitude cos(2 pi f t + phase)).
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let model = super::load_model(args.model.as_ref())?;
    let assembly = Assembly::new(&model)?;
    let configuration = Configuration::parse(&assembly, &args.configuration)?;
    let at = match &args.at {
        Some(name) => frequency::node_index(&assembly, "--at", name)?,
        None => assembly.input,
    };
    let frequencies = parse_frequencies("--frequencies", &args.frequencies)?;
    frequency::check_damping("--modal-damping", args.modal_damping)?;
    let options = HarmonicOptions {
        modal_damping: args.modal_damping,
        method: Method::parse("--method", &args.method)?,
        modes: args.modes,
    };
    let r = harmonic(
        &assembly,
        &configuration,
        &options,
        at,
        args.amplitude,
        &frequencies,
    )
    .context("harmonic response")?;
    if args.json {
        let response: Map<String, Value> = r
            .nodes
            .iter()
            .enumerate()
            .map(|(i, name)| {
                (
                    name.clone(),
                    json!({"speed_amplitude": r.speed_amplitude[i], "phase_rad": r.phase_rad[i]}),
                )
            })
            .collect();
        let out = json!({
            "model": model.name,
            "configuration": configuration.describe(&assembly),
            "at": assembly.dofs[at].name,
            "amplitude": args.amplitude,
            "method": args.method,
            "modal_damping": args.modal_damping,
            "frequencies_hz": r.frequencies_hz,
            "response": response,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{}: torque {} N·m cos(2 pi f t) at {}, {} method, modal damping {}; speed amplitude [rad/s] at the output nodes",
        model.name, args.amplitude, assembly.dofs[at].name, args.method, args.modal_damping
    );
    let names: Vec<&str> = model
        .outputs
        .iter()
        .map(|&i| model.nodes[i].name.as_str())
        .collect();
    print!("{:>12}", "f [Hz]");
    for n in &names {
        print!("  {:>14}", n);
    }
    println!();
    for (k, f) in r.frequencies_hz.iter().enumerate() {
        print!("{f:>12.4}");
        for &i in &model.outputs {
            print!("  {:>14.6e}", r.speed_amplitude[i][k]);
        }
        println!();
    }
    Ok(())
}
