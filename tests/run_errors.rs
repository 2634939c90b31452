//! A transient run that cannot give finite numbers stops with an error naming the time and the
//! load that overflowed, and the CLI exits non-zero with one line naming the files; scenario
//! values out of range are refused by field.

use driveline::model::Model;
use driveline::transient::run::RunError;
use driveline::transient::{self, Scenario};
use std::path::{Path, PathBuf};

const SCENARIO: &str = "format = \"driveline-scenario/1\"\nduration = 0.002\nstep = 1.0e-4\ninitial_rpm = 1000.0\n[excitation]\nmean_torque = 10.0\n";

fn car() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/compact_fwd_car.toml"),
    )
    .unwrap()
}

/// The compact car with an aerodynamic coefficient inside the validation bound whose force
/// overflows the state in the first step.
fn overflowing_car() -> String {
    let text = car();
    assert!(text.contains("\naero = 0.38"));
    text.replace("\naero = 0.38", "\naero = 1e150")
}

fn scenario_error(text: &str) -> String {
    Scenario::from_toml_str(text, "bad.toml", None)
        .unwrap_err()
        .to_string()
}

#[test]
fn a_state_that_overflows_stops_the_run_naming_time_and_load() {
    let model = Model::from_toml_str(&overflowing_car(), "car.toml").unwrap();
    let scenario = Scenario::from_toml_str(SCENARIO, "s.toml", None).unwrap();
    let e = transient::run(&model, &scenario, scenario.solver_options(), &mut |_| {}).unwrap_err();
    assert!(matches!(e, RunError::NotFinite { .. }), "{e:?}");
    let text = e.to_string();
    for part in [
        "no longer finite at t = 0.0001 s",
        "the road load on node 'vehicle'",
        "far out of range",
    ] {
        assert!(text.contains(part), "{text:?} lacks {part:?}");
    }
}

#[test]
fn scenario_values_out_of_range_are_refused_by_field() {
    for (from, to, parts) in [
        (
            "initial_rpm = 1000.0",
            "initial_rpm = 1e300",
            &["'initial_rpm'", "1e300", "at most 1e150"][..],
        ),
        (
            "mean_torque = 10.0",
            "mean_torque = 1e300",
            &["'excitation.mean_torque'", "at most 1e150"],
        ),
        (
            "step = 1.0e-4",
            "step = 1e-12",
            &["'step'", "1e-12 s is out of range", "from 1e-8 s to 1 s"],
        ),
        (
            "step = 1.0e-4",
            "step = 5e-324",
            &["'step'", "out of range"],
        ),
        ("step = 1.0e-4", "step = 2.0", &["'step'", "out of range"]),
    ] {
        let msg = scenario_error(&SCENARIO.replace(from, to));
        assert!(msg.starts_with("bad.toml: field "), "{msg}");
        for p in parts {
            assert!(msg.contains(p), "{msg:?} lacks {p:?}");
        }
    }
    let orders = format!("{SCENARIO}orders = [{{ order = 2.0, amplitude = 1e200 }}]\n");
    let msg = scenario_error(&orders);
    assert!(msg.contains("'excitation.orders[1].amplitude'"), "{msg}");
    let msg = scenario_error(&SCENARIO.replace("[excitation]", "[excitation"));
    assert_eq!(
        msg,
        "bad.toml: line 5, column 12: unclosed table, expected `]`"
    );
}

/// Runs the CLI in a fresh directory with the given files.
fn cli(files: &[(&str, &str)], args: &[&str]) -> (bool, String) {
    let dir = std::env::temp_dir().join(format!(
        "driveline-run-errors-{}-{}",
        std::process::id(),
        args.join("-").replace('/', "_")
    ));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_driveline"))
        .current_dir(&dir)
        .args(args)
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_cli_exits_non_zero_on_an_overflow_and_names_the_files_once() {
    let (ok, err) = cli(
        &[("car.toml", &overflowing_car()), ("s.toml", SCENARIO)],
        &[
            "transient",
            "car.toml",
            "--scenario",
            "s.toml",
            "--output",
            "out.csv",
        ],
    );
    assert!(!ok);
    assert!(
        err.starts_with(
            "error: car.toml: scenario s.toml: the state is no longer finite at t = 0.0001 s"
        ),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    // A model error names the file once, on one line.
    let (ok, err) = cli(
        &[(
            "car.toml",
            &car().replace("preload_drive = 4.0", "preload_drive = 1e308"),
        )],
        &["modal", "car.toml"],
    );
    assert!(!ok);
    assert_eq!(
        err.trim_end(),
        "error: car.toml: element 'clutch': field 'preload_drive': 1e308 is out of range: at most 1e150 (the solution's products would overflow)"
    );
    let missing: PathBuf = ["no", "such.toml"].iter().collect();
    let (ok, err) = cli(&[], &["modal", missing.to_str().unwrap()]);
    assert!(!ok);
    assert_eq!(
        err.trim_end(),
        "error: no/such.toml: cannot read the model file: No such file or directory (os error 2)"
    );
}
