//! Mutation test of the shipped models: every numeric field of every node, element and load
//! of each example model set in turn to a value out of range (negative, zero, huge, a string)
//! or removed. Each mutant either loads and then runs (modes of its default configuration and
//! ten transient steps) or is refused with one line that names the file, the item and the
//! field; nothing panics.

use driveline::model::Model;
use driveline::transient::{Simulator, SolverOptions};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

const MODELS: [&str; 5] = [
    "compact_fwd_car.toml",
    "light_van.toml",
    "paper_test_rig.toml",
    "idle_rattle_gearbox.toml",
    "runup_test_rig.toml",
];

/// The mutations of one numeric value.
fn mutations() -> Vec<(&'static str, Option<toml::Value>)> {
    vec![
        ("negative", Some(toml::Value::Float(-1.0))),
        ("zero", Some(toml::Value::Float(0.0))),
        ("huge", Some(toml::Value::Float(1e300))),
        ("string", Some(toml::Value::String("x".into()))),
        ("removed", None),
    ]
}

/// What became of one mutant.
enum Outcome {
    Ran,
    Refused(String),
}

fn outcome(text: &str, file: &str) -> Outcome {
    let model = match Model::from_toml_str(text, file) {
        Ok(m) => m,
        Err(e) => return Outcome::Refused(e.to_string()),
    };
    let options = SolverOptions {
        modes: Some(8),
        ..SolverOptions::default()
    };
    let mut sim = match Simulator::new(&model, options) {
        Ok(s) => s,
        Err(e) => return Outcome::Refused(e.to_string()),
    };
    if let Err(e) = sim.initialize(1000.0, 20.0) {
        return Outcome::Refused(e.to_string());
    }
    for _ in 0..10 {
        if let Err(e) = sim.step(20.0) {
            return Outcome::Refused(e.to_string());
        }
    }
    Outcome::Ran
}

#[test]
fn mutated_example_models_run_or_are_refused_by_file_item_and_field() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    let (mut ran, mut refused, mut mutants) = (0, 0, 0);
    let mut failures = Vec::new();
    for name in MODELS {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let table: toml::Table = toml::from_str(&text).unwrap();
        for list in ["node", "element", "load"] {
            let Some(items) = table.get(list).and_then(|v| v.as_array()) else {
                continue;
            };
            for (index, item) in items.iter().enumerate() {
                let item = item.as_table().unwrap();
                let label = item
                    .get("name")
                    .and_then(|v| v.as_str())
                    .map(|n| format!("'{n}'"));
                for (key, value) in item {
                    if !(value.is_float() || value.is_integer()) {
                        continue;
                    }
                    for (what, replacement) in mutations() {
                        let mut mutant = table.clone();
                        let entry = mutant[list].as_array_mut().unwrap()[index]
                            .as_table_mut()
                            .unwrap();
                        match &replacement {
                            Some(v) => {
                                entry.insert(key.clone(), v.clone());
                            }
                            None => {
                                entry.remove(key);
                            }
                        }
                        let text = toml::to_string(&mutant).unwrap();
                        mutants += 1;
                        let place = format!("{name} {list}[{index}].{key} {what}");
                        match catch_unwind(AssertUnwindSafe(|| outcome(&text, name))) {
                            Err(_) => failures.push(format!("{place}: panicked")),
                            Ok(Outcome::Ran) => ran += 1,
                            Ok(Outcome::Refused(message)) => {
                                refused += 1;
                                // One line, naming the file and (for a value the model
                                // cannot take) the item and a field.
                                let names_item =
                                    label.as_ref().is_none_or(|l| message.contains(l.as_str()))
                                        || message.contains("node '")
                                        || message.contains("element '");
                                if message.contains('\n')
                                    || !message.contains(name)
                                    || !names_item
                                    || !message.contains("field '")
                                {
                                    failures.push(format!("{place}: {message}"));
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    eprintln!("{mutants} mutants: {ran} ran, {refused} refused");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        refused > mutants / 2 && ran > 0,
        "{ran} ran, {refused} refused"
    );
}
