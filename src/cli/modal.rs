//! `driveline modal`: natural frequencies and mode shapes of a configuration.

use driveline::assembly::Assembly;
use driveline::laws::Configuration;
use driveline::modal::{self, RIGID_BODY_HZ, mode_energy};
use serde_json::{Map, Value, json};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Model file (TOML or .json); the embedded compact FWD car when omitted.
    model: Option<PathBuf>,
    /// Non-default states, e.g. `clutch=drive2,gear3=open` (clutch: driveN/coastN; backlash
    /// mesh: contact, coast or open). Default: first drive stage, every mesh in contact.
    #[arg(long, default_value = "")]
    configuration: String,
    /// Number of lowest modes to compute and print (default: all).
    #[arg(long)]
    modes: Option<usize>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let model = super::load_model(args.model.as_ref())?;
    let assembly = Assembly::new(&model)?;
    let configuration = Configuration::parse(&assembly, &args.configuration)?;
    let modes = modal::solve(&assembly, &configuration, args.modes)?;
    let frequencies = modes.frequencies_hz();
    let mut list = Vec::new();
    for (k, &f) in frequencies.iter().enumerate() {
        let mut shape = modes.full_shape(&assembly, k);
        let largest = shape
            .iter()
            .copied()
            .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
        if largest != 0.0 {
            shape.iter_mut().for_each(|x| *x /= largest);
        }
        let energy = mode_energy(&assembly, &configuration, &shape, modes.eigenvalues[k]);
        list.push((k, f, shape, energy));
    }
    if args.json {
        let by_node = |values: &[f64]| -> Map<String, Value> {
            assembly
                .dofs
                .iter()
                .zip(values)
                .map(|(d, &v)| (d.name.clone(), json!(v)))
                .collect()
        };
        let out = json!({
            "model": model.name,
            "dofs": assembly.reduced_dim,
            "nodes": assembly.dofs.len(),
            "configuration": configuration.describe(&assembly),
            "rigid_body_modes": modes.rigid_body_count(),
            "modes": list.iter().map(|(k, f, shape, energy)| json!({
                "index": k,
                "frequency_hz": f,
                "shape": by_node(shape),
                "kinetic_energy": by_node(&energy.kinetic),
                "strain_energy": assembly.element_names.iter().zip(&energy.strain)
                    .map(|(n, &v)| (n.clone(), json!(v))).collect::<Map<String, Value>>(),
            })).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{}: {} degrees of freedom ({} nodes), configuration {}",
        model.name,
        assembly.reduced_dim,
        assembly.dofs.len(),
        match configuration.describe(&assembly) {
            d if d.is_empty() => "(linear model)".to_string(),
            d => d,
        }
    );
    println!(
        "{:>4}  {:>14}  {:<44}  strain energy (largest shares)",
        "mode", "frequency [Hz]", "kinetic energy (largest shares)"
    );
    for (k, f, _, energy) in &list {
        let top = |names: &mut dyn Iterator<Item = (&str, f64)>| -> String {
            let mut v: Vec<(&str, f64)> = names.filter(|(_, s)| *s >= 0.05).collect();
            v.sort_by(|a, b| b.1.total_cmp(&a.1));
            v.iter()
                .take(3)
                .map(|(n, s)| format!("{n} {:.0}%", 100.0 * s))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let kinetic = top(&mut assembly
            .dofs
            .iter()
            .map(|d| d.name.as_str())
            .zip(energy.kinetic.iter().copied()));
        let strain = if *f < RIGID_BODY_HZ {
            "rigid-body mode".to_string()
        } else {
            top(&mut assembly
                .element_names
                .iter()
                .map(|n| n.as_str())
                .zip(energy.strain.iter().copied()))
        };
        println!("{k:>4}  {f:>14.3}  {kinetic:<44}  {strain}");
    }
    Ok(())
}
