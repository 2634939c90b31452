//! The truncated pseudo-modal solver stays stable when a loose-gear mesh chatters against a
//! basis that has dropped its stiff local contact mode: two variants of the compact car (clutch
//! main stage 1000 N·m/rad; no clutch hysteresis), a tip-in with 20 modes against the full
//! solver. A projection at a switch that raised the kinetic + strain energy would let both runs
//! diverge (speeds without bound, thousands of switches); the switch projection never raises it.

use driveline::model::Model;
use driveline::transient::{self, Scenario, SolverKind};

mod common;

const CAR: &str = include_str!("../examples/compact_fwd_car.toml");

/// The tip-in 6.2 -> 80 N·m at 2000 rpm, 20 modes, 6 % modal damping.
const SURGE: &str = r#"
format = "driveline-scenario/1"
duration = 3.0
step = 1.0e-4
output_interval = 1.0e-3
initial_rpm = 2000.0
solver = "pseudo-modal"
modes = 20
modal_damping = 0.06
[excitation]
node = "flywheel"
mean_torque = [[0.0, 6.2], [0.05, 6.2], [0.10, 80.0]]
"#;

fn variant(replacements: &[(&str, &str)]) -> String {
    let mut text = CAR.to_string();
    for (from, to) in replacements {
        assert!(
            text.contains(from),
            "the example no longer contains {from:?}"
        );
        text = text.replace(from, to);
    }
    text
}

fn compare(name: &str, text: &str) {
    let scenario = Scenario::from_toml_str(SURGE, "surge.toml", None).unwrap();
    let model = Model::from_toml_str(text, &format!("{name}.toml")).unwrap();
    let model = scenario.apply_to(&model).unwrap();
    let mut options = scenario.solver_options();
    assert_eq!(options.modes, Some(20));
    let modal = transient::run(&model, &scenario, options.clone(), &mut |_| {}).unwrap();
    options.solver = SolverKind::Full;
    let full = transient::run(&model, &scenario, options, &mut |_| {}).unwrap();
    let a = modal.recording.column("flywheel.speed").unwrap();
    let b = full.recording.column("flywheel.speed").unwrap();
    let t = full.recording.column("time").unwrap();
    let rms = common::rms_difference(&a, &b);
    let start = t.partition_point(|&x| x < 0.3);
    let osc = transient::oscillation(&t[start..], &b[start..]).unwrap();
    let switches = |r: &transient::RunOutput| r.summary.configuration_switches;
    let (sm, sf) = (switches(&modal), switches(&full));
    eprintln!(
        "{name}: flywheel speed RMS difference {rms:.3e} rad/s, oscillation amplitude {:.3} \
         rad/s, ratio {:.2e}; switches {sm} (20 modes) vs {sf} (full)",
        osc.amplitude,
        rms / osc.amplitude
    );
    // The surging response is carried by the low modes: the truncation must not show in it
    // (the same bound as the unmodified car in transient_scenarios.rs).
    assert!(rms < 0.01 * osc.amplitude, "{name}: RMS {rms}");
    // The divergence showed as chatter of the loose-gear meshes (thousands of switches); the
    // truncated basis resolves the mesh contacts less sharply than the full solver, but the
    // number of contact changes stays of the same order.
    assert!(sm <= 2 * sf, "{name}: {sm} switches against {sf}");
}

#[test]
fn stiff_clutch_main_stage_with_twenty_modes_follows_the_full_solver() {
    let text = variant(&[(
        "stiffness = 600.0,  hysteresis = 12.0",
        "stiffness = 1000.0,  hysteresis = 12.0",
    )]);
    compare("k1000", &text);
}

#[test]
fn clutch_without_hysteresis_with_twenty_modes_follows_the_full_solver() {
    let text = variant(&[
        ("hysteresis = 2.0 }", "hysteresis = 0.0 }"),
        ("hysteresis = 12.0 }", "hysteresis = 0.0 }"),
        ("hysteresis = 8.0 }", "hysteresis = 0.0 }"),
    ]);
    assert!(!text.contains("hysteresis = 2.0") && !text.contains("hysteresis = 12.0"));
    compare("nohyst", &text);
}
