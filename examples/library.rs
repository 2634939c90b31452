//! The library from Rust: load the compact car, print its natural frequencies in its default
//! configuration, and run the tip-in scenario of `examples/surging_tip_in.toml`.
//!
//! `cargo run --release --example library`

use driveline::{Assembly, Configuration, Model, Scenario};
use std::path::Path;

/// What the example found: the natural frequencies (Hz) and the measured surging frequency.
pub struct Findings {
    /// Natural frequencies of the default configuration, Hz, ascending.
    pub frequencies_hz: Vec<f64>,
    /// The surging frequency measured on the flywheel speed after the tip-in, Hz (none when
    /// the speed did not oscillate).
    pub surging_hz: Option<f64>,
    /// The first elastic natural frequency of the configuration the tip-in loads, Hz.
    pub loaded_first_hz: Option<f64>,
}

/// Runs the example from the repository's `examples/` directory.
pub fn run(examples: &Path) -> driveline::Result<Findings> {
    let model = Model::from_path(&examples.join("compact_fwd_car.toml"))?;
    let assembly = Assembly::new(&model)?;
    let configuration = Configuration::default_for(&assembly);
    let modes = driveline::modal::solve(&assembly, &configuration, None)?;
    let frequencies_hz = modes.frequencies_hz();
    println!(
        "natural frequencies ({}):",
        configuration.describe(&assembly)
    );
    for (k, f) in frequencies_hz.iter().enumerate() {
        println!("  mode {:2}: {f:9.2} Hz", k + 1);
    }

    let scenario = Scenario::from_path(&examples.join("surging_tip_in.toml"))?;
    let loaded = scenario.apply_to(&model)?;
    let out =
        driveline::transient::run(&loaded, &scenario, scenario.solver_options(), &mut |_| {})?;
    let surging = out.summary.surging.as_ref();
    let findings = Findings {
        frequencies_hz,
        surging_hz: surging.and_then(|s| s.frequency_hz),
        loaded_first_hz: surging.and_then(|s| s.first_natural_frequency_hz),
    };
    println!(
        "tip-in: surging at {:?} Hz, first natural frequency of the loaded configuration {:?} Hz",
        findings.surging_hz, findings.loaded_first_hz
    );
    Ok(findings)
}

fn main() -> driveline::Result<()> {
    run(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples")).map(|_| ())
}
