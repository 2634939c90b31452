//! `driveline modal`: natural frequencies and mode shapes of a configuration.

use driveline::assembly::Assembly;
use driveline::laws::Configuration;
use driveline::modal::{self, RIGID_BODY_HZ, mode_energy};
use serde::{Serialize, Serializer};
use std::io::{BufWriter, Write};
use std::path::PathBuf;

/// Modes computed and printed when `--modes` is not given.
const DEFAULT_MODES: usize = 50;

#[derive(clap::Args)]
pub struct Args {
    /// Model file (TOML or .json); the embedded compact FWD car when omitted.
    model: Option<PathBuf>,
    /// Non-default states, e.g. `clutch=drive2,gear3=open` (clutch: driveN/coastN; backlash
    /// mesh: contact, coast or open). Default: first drive stage, every mesh in contact.
    #[arg(long, default_value = "")]
    configuration: String,
    /// Number of lowest modes to compute and print (all when the model has fewer coordinates)
    ///
    /// The default, 50, covers every mode of the shipped drivelines (6 to 27 coordinates) and
    /// more than the 20 the transient keeps by default, while bounding the cost and the output
    /// of a finely meshed shaft, whose higher modes are the mesh's rather than the driveline's:
    /// both grow as modes times nodes (a 1000-node chain prints 50 shapes, not 1000).
    #[arg(long, default_value_t = DEFAULT_MODES)]
    modes: usize,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// The JSON object of the command (DESIGN.md and README), in its key order.
#[derive(Serialize)]
struct Output<'a> {
    model: &'a str,
    dofs: usize,
    nodes: usize,
    configuration: String,
    rigid_body_modes: usize,
    modes: Vec<ModeJson<'a>>,
}

/// One mode of [`Output`].
#[derive(Serialize)]
struct ModeJson<'a> {
    index: usize,
    frequency_hz: f64,
    shape: ByName<'a>,
    kinetic_energy: ByName<'a>,
    strain_energy: ByName<'a>,
}

/// Values keyed by node or element name: a JSON object serialized entry by entry.
struct ByName<'a>(&'a [&'a str], &'a [f64]);

impl Serialize for ByName<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_map(self.0.iter().zip(self.1))
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let model = super::load_model(args.model.as_ref())?;
    let assembly = Assembly::new(&model)?;
    let configuration = Configuration::parse(&assembly, &args.configuration)?;
    let modes = modal::solve(&assembly, &configuration, Some(args.modes))?;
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
        let nodes: Vec<&str> = assembly.dofs.iter().map(|d| d.name.as_str()).collect();
        let elements: Vec<&str> = assembly.element_names.iter().map(|n| n.as_str()).collect();
        let out = Output {
            model: &model.name,
            dofs: assembly.reduced_dim,
            nodes: assembly.dofs.len(),
            configuration: configuration.describe(&assembly),
            rigid_body_modes: modes.rigid_body_count(),
            modes: list
                .iter()
                .map(|(k, f, shape, energy)| ModeJson {
                    index: *k,
                    frequency_hz: *f,
                    shape: ByName(&nodes, shape),
                    kinetic_energy: ByName(&nodes, &energy.kinetic),
                    strain_energy: ByName(&elements, &energy.strain),
                })
                .collect(),
        };
        // Written as it is serialized: the output of a large model is never held as a tree.
        let mut stdout = BufWriter::new(std::io::stdout().lock());
        serde_json::to_writer_pretty(&mut stdout, &out)?;
        writeln!(stdout)?;
        stdout.flush()?;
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
