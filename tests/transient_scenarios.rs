//! Scenario-level checks: energy balance, truncated pseudo-modal vs full, surging frequency,
//! bit-exact replay, and the error messages of bad scenario files.

use driveline::assembly::Assembly;
use driveline::model::Model;
use driveline::transient::{self, Scenario, Simulator, SimulatorState, SolverKind};
use std::path::PathBuf;

mod common;

use common::example;

fn surging() -> (Model, Scenario) {
    let scenario = Scenario::from_path(&example("surging_tip_in.toml")).unwrap();
    let model = Model::from_path(scenario.model.as_ref().unwrap()).unwrap();
    (scenario.apply_to(&model).unwrap(), scenario)
}

#[test]
fn energy_balance_of_the_tip_in() {
    let (model, scenario) = surging();
    // The torque held over each step (an FMU's input) and the scenario's law at each step's
    // end (the trapezoidal rule: the work of the mean of the two ends' torques).
    for (kind, modes, at_ends) in [
        (SolverKind::Full, None, false),
        (SolverKind::PseudoModal, Some(1000), false),
        (SolverKind::Full, None, true),
        (SolverKind::PseudoModal, Some(1000), true),
    ] {
        let mut options = scenario.solver_options();
        options.solver = kind;
        options.modes = modes;
        options.max_frequency_hz = None;
        let mut sim = Simulator::new(&model, options).unwrap();
        sim.track_energy(true);
        let ex = &scenario.excitation;
        sim.initialize(scenario.initial_rpm, ex.mean_at(0.0))
            .unwrap();
        if at_ends {
            sim.set_torque(ex.torque(
                0.0,
                sim.angle(sim.assembly().input_node()),
                sim.speed(sim.assembly().input_node()),
            ))
            .unwrap();
        }
        let initial = sim.energy();
        for _ in 0..10_000 {
            if at_ends {
                sim.step_with(ex).unwrap();
            } else {
                let t = ex.torque(
                    sim.time(),
                    sim.angle(sim.assembly().input_node()),
                    sim.speed(sim.assembly().input_node()),
                );
                sim.step(t).unwrap();
            }
        }
        let e = sim.energy();
        let residual = e.residual(&initial);
        eprintln!(
            "{kind:?}, torque at the ends {at_ends}: work {:.3} J, kinetic +{:.3}, strain +{:.4}, viscous {:.4}, modal {:.4}, \
             hysteresis {:.4}, drag {:.4}, road {:.4}; residual {residual:.3e} J ({:.2e} of the work), {} switches",
            e.engine_work,
            e.kinetic - initial.kinetic,
            e.strain - initial.strain,
            e.viscous,
            e.modal,
            e.hysteresis,
            e.drag,
            e.road_load,
            residual / e.engine_work,
            sim.switches()
        );
        // Average-acceleration Newmark balances energy exactly within a configuration (work of
        // the mean force over dx = h (v0 + v1)/2); what remains is round-off on ~1e5 J of
        // kinetic energy (1e-16 x 1e5 x 1e4 steps), the Newton tolerance and the strain energy
        // jump 1/2 dk (delta - b)^2 of each crossing located to ~1e-12 of the measure.
        assert!(
            residual.abs() < 1e-6 * e.engine_work,
            "{kind:?}: residual {residual}"
        );
        assert!(e.hysteresis > 0.0 && e.modal > 0.0 && e.road_load > 0.0 && e.drag > 0.0);
    }
}

#[test]
fn truncated_pseudo_modal_follows_the_full_solver_and_surging_matches_the_first_mode() {
    let (model, scenario) = surging();
    let mut options = scenario.solver_options();
    let modal = transient::run(&model, &scenario, options.clone(), &mut |_| {}).unwrap();
    options.solver = SolverKind::Full;
    let full = transient::run(&model, &scenario, options, &mut |_| {}).unwrap();
    let a = modal.recording.column("flywheel.speed").unwrap();
    let b = full.recording.column("flywheel.speed").unwrap();
    let t = full.recording.column("time").unwrap();
    let rms = common::rms_difference(&a, &b);
    let start = t.partition_point(|&x| x < 0.3);
    let osc = transient::oscillation(&t[start..], &b[start..]).unwrap();
    eprintln!(
        "flywheel speed RMS difference {rms:.3e} rad/s, oscillation amplitude {:.3} rad/s, ratio {:.2e}",
        osc.amplitude,
        rms / osc.amplitude
    );
    assert!(rms < 0.01 * osc.amplitude);
    // The loaded configuration is the clutch's main drive stage (paper: 4.34 Hz computed).
    assert_surges_at_the_first_mode_in_the_main_stage(&modal);
}

/// The surging summary: measured within 5 % of the first natural frequency of the loaded
/// configuration, which is the clutch's main drive stage.
fn assert_surges_at_the_first_mode_in_the_main_stage(out: &transient::RunOutput) {
    let s = out.summary.surging.as_ref().unwrap();
    let measured = s.frequency_hz.unwrap();
    let natural = s.first_natural_frequency_hz.unwrap();
    eprintln!("surging {measured:.4} Hz, first natural frequency {natural:.4} Hz");
    assert!(((measured - natural) / natural).abs() < 0.05);
    assert!(s.loaded_configuration.contains("clutch=drive2"));
}

#[test]
fn van_backout_pseudo_modal_follows_the_full_solver() {
    // The loose 3rd pinion rattles in the back-out while the final drive and the 1st-gear mesh
    // open and close; a basis of the 20 lowest modes used to lose the pinion's contact mode
    // (every open mesh adds a rigid-body mode) and sent it to 1e17 rpm.
    let scenario = Scenario::from_path(&example("van_backout_disengage.toml")).unwrap();
    let model = Model::from_path(scenario.model.as_ref().unwrap()).unwrap();
    let model = scenario.apply_to(&model).unwrap();
    let mut options = scenario.solver_options();
    assert_eq!(options.solver, SolverKind::PseudoModal);
    assert_eq!(options.modes, Some(20));
    let modal = transient::run(&model, &scenario, options.clone(), &mut |_| {}).unwrap();
    options.solver = SolverKind::Full;
    let full = transient::run(&model, &scenario, options, &mut |_| {}).unwrap();
    let t = full.recording.column("time").unwrap();
    let start = t.partition_point(|&x| x < 2.0);
    for node in ["crown", "gear3_pinion", "flywheel"] {
        let name = format!("{node}.speed");
        let a = modal.recording.column(&name).unwrap();
        let b = full.recording.column(&name).unwrap();
        let rms = common::rms_difference(&a, &b);
        // Amplitude of the back-out and ring-down oscillation (half the peak-to-peak after 2 s).
        let (lo, hi) = b[start..]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                (l.min(x), h.max(x))
            });
        let amplitude = 0.5 * (hi - lo);
        eprintln!(
            "{node}: RMS difference {rms:.3e} rad/s over the run, back-out amplitude {amplitude:.3} rad/s, ratio {:.2e}",
            rms / amplitude
        );
        // 1 %: the pinion's rattle amplifies any difference. With all 26 modes kept, where
        // both solvers integrate the same equations, round-off alone gives 5.3e-3 on the pinion
        // and 4.3e-4 on the crown; the 20-mode basis gives 4.2e-3 and 2.7e-4, so the bound
        // sits a factor 2 above that floor on the pinion.
        assert!(rms < 0.01 * amplitude, "{node}: {rms} vs {amplitude}");
    }
}

#[test]
fn snapshot_restore_replays_bit_exactly_and_corrupt_buffers_are_rejected() {
    let (model, scenario) = surging();
    let mut sim = Simulator::new(&model, scenario.solver_options()).unwrap();
    let ex = &scenario.excitation;
    sim.initialize(scenario.initial_rpm, ex.mean_at(0.0))
        .unwrap();
    let drive = |sim: &mut Simulator, n: usize| -> Vec<f64> {
        (0..n)
            .map(|_| {
                let input = sim.assembly().input_node();
                let t = ex.torque(sim.time(), sim.angle(input), sim.speed(input));
                sim.step(t).unwrap();
                sim.speed(input)
            })
            .collect()
    };
    drive(&mut sim, 2500);
    let bytes = sim.snapshot().to_bytes();
    let first = drive(&mut sim, 2000);
    let state = SimulatorState::from_bytes(&bytes).unwrap();
    // A fresh simulator (empty cache) replays the same numbers.
    let mut other = Simulator::new(&model, scenario.solver_options()).unwrap();
    other.restore(&state).unwrap();
    let second = drive(&mut other, 2000);
    assert!(
        first
            .iter()
            .zip(&second)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    let mut bad = bytes.clone();
    bad[40] ^= 1;
    let msg = SimulatorState::from_bytes(&bad).unwrap_err().to_string();
    assert!(msg.contains("checksum"), "{msg}");
    assert!(SimulatorState::from_bytes(&bytes[..bytes.len() - 1]).is_err());
    // A state of another format version (its checksum valid) is refused by its version.
    let mut version = bytes[..bytes.len() - 8].to_vec();
    version[8] = 9; // after the 8 magic bytes
    let sum = driveline::snapshot::checksum(&version);
    version.extend_from_slice(&sum.to_le_bytes());
    let msg = SimulatorState::from_bytes(&version)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("version 9"), "{msg}");
}

#[test]
fn bad_scenarios_name_the_file_and_the_field() {
    let base = "format = \"driveline-scenario/1\"\nduration = 1.0\nstep = 1.0e-4\noutput_interval = 1.0e-3\n";
    let err = |text: &str| {
        Scenario::from_toml_str(text, "bad.toml", None)
            .unwrap_err()
            .to_string()
    };
    let m = err(&base.replace("driveline-scenario/1", "driveline-scenario/2"));
    assert!(
        m.starts_with("bad.toml: field 'format'") && m.contains("driveline-scenario/2"),
        "{m}"
    );
    let m = err(&base.replace("step = 1.0e-4", "step = 0.0"));
    assert!(
        m.starts_with("bad.toml: field 'step'") && m.contains("positive"),
        "{m}"
    );
    let m = err(&base.replace("step = 1.0e-4", "step = -1.0e-4"));
    assert!(m.starts_with("bad.toml: field 'step'"), "{m}");
    let m = err(&base.replace("output_interval = 1.0e-3", "output_interval = 1.5e-4"));
    assert!(
        m.starts_with("bad.toml: field 'output_interval'") && m.contains("multiple"),
        "{m}"
    );
    let m = err(&format!("{base}stepp = 3\n"));
    assert!(
        m.starts_with("bad.toml: ") && m.contains("unknown field `stepp`"),
        "{m}"
    );
    let m = err(&format!("{base}[excitation]\nnod = \"x\"\n"));
    assert!(m.contains("unknown field `nod`"), "{m}");
    // The excitation node is checked against the model.
    let s = Scenario::from_toml_str(
        &format!("{base}[excitation]\nnode = \"crankshaft\"\n"),
        "bad.toml",
        None,
    )
    .unwrap();
    let m = s.apply_to(&Model::default_model()).unwrap_err().to_string();
    assert!(
        m.starts_with("bad.toml: field 'excitation.node'") && m.contains("crankshaft"),
        "{m}"
    );
    let s = Scenario::from_toml_str(
        &format!("{base}[excitation]\nnode = \"vehicle\"\n"),
        "bad.toml",
        None,
    )
    .unwrap();
    let m = s.apply_to(&Model::default_model()).unwrap_err().to_string();
    assert!(m.contains("translation node"), "{m}");
    let m = err(&format!(
        "{base}[excitation]\nmean_torque = [[0.0, 1.0], [0.0, 2.0]]\n"
    ));
    assert!(
        m.starts_with("bad.toml: field 'excitation.mean_torque'") && m.contains("increase"),
        "{m}"
    );
    let m = err(&format!("{base}solver = \"euler\"\n"));
    assert!(m.starts_with("bad.toml: field 'solver'"), "{m}");
    let m = Scenario::from_path(&PathBuf::from("/nonexistent/s.toml"))
        .unwrap_err()
        .to_string();
    assert!(m.starts_with("/nonexistent/s.toml: cannot read"), "{m}");
}

#[test]
fn an_engine_torque_inside_the_clutch_preload_band_starts_settled() {
    // compact_fwd_car's clutch: preloads P_d = 4 and P_r = 3 N·m, idle stages of 18 N·m/rad
    // with a hysteresis of 2 N·m up to 0.0524 rad (drive) and 0.0349 rad (coast). A static
    // clutch torque between -P_r and P_d holds the clutch at zero deflection (a static
    // iteration that alternates between its drive and coast sides and starts from the last one
    // would put -1131 N·m through the clutch at 0 N·m, the coast stop pins).
    let model = Model::from_path(&example("compact_fwd_car.toml")).unwrap();
    let clutch = Assembly::new(&model).unwrap().element("clutch").unwrap();
    // Inside the idle stages: at most the preload, the hysteresis and the idle spring at the
    // end of the longer idle stage.
    let bound = 4.0 + 2.0 + 18.0 * 0.0524;
    // At rest (0 rpm) every mesh is unloaded too, at its flank: the static iteration used to
    // alternate their flanks on the rounding's sign and start from the coast stop pins.
    for (rpm, torque) in [(2000.0, 0.0), (2000.0, 2.0), (2000.0, -2.9), (0.0, 0.0)] {
        let mut sim = Simulator::new(&model, transient::SolverOptions::default()).unwrap();
        sim.initialize(rpm, torque).unwrap();
        let start = sim.configuration().describe(sim.assembly());
        assert!(
            start.starts_with("clutch=held,"),
            "{rpm} rpm, {torque} N·m: {start}"
        );
        let unsettled: Vec<_> = sim
            .warnings()
            .iter()
            .filter(|w| w.contains("did not settle"))
            .collect();
        assert!(
            unsettled.is_empty(),
            "{rpm} rpm, {torque} N·m: {unsettled:?}"
        );
        let mut worst = sim.element_output(clutch).abs();
        for _ in 0..500 {
            sim.step(torque).unwrap();
            worst = worst.max(sim.element_output(clutch).abs());
        }
        assert!(
            worst <= bound,
            "{rpm} rpm, {torque} N·m: clutch torque up to {worst} N·m"
        );
    }
}

/// The car driven by the engine model (examples/engine_tip_in.toml): the surging, measured on
/// the flywheel speed's mean over each engine cycle, at the first natural frequency of the
/// loaded configuration, and the two solvers agreeing on that mean speed while the loose gears
/// rattle under the firing pulses.
#[test]
fn the_engine_driven_tip_in_surges_at_the_first_mode_with_both_solvers() {
    let scenario = Scenario::from_path(&example("engine_tip_in.toml")).unwrap();
    let model = Model::from_path(scenario.model.as_ref().unwrap()).unwrap();
    let model = scenario.apply_to(&model).unwrap();
    let mut options = scenario.solver_options();
    let modal = transient::run(&model, &scenario, options.clone(), &mut |_| {}).unwrap();
    options.solver = SolverKind::Full;
    let full = transient::run(&model, &scenario, options, &mut |_| {}).unwrap();
    let mean = |out: &transient::RunOutput| {
        let r = &out.recording;
        transient::cycle_mean(
            &r.column("time").unwrap(),
            &r.column("flywheel.angle").unwrap(),
            &r.column("flywheel.speed").unwrap(),
            4.0 * std::f64::consts::PI,
        )
        .unwrap()
    };
    let ((t, a), (_, b)) = (mean(&modal), mean(&full));
    let rms = common::rms_difference(&a, &b);
    let start = t.partition_point(|&x| x < 0.31);
    let osc = transient::oscillation(&t[start..], &b[start..]).unwrap();
    eprintln!(
        "cycle-mean flywheel speed: RMS difference {rms:.3e} rad/s, oscillation amplitude {:.3} rad/s",
        osc.amplitude
    );
    assert!(rms < 0.01 * osc.amplitude);
    for out in [&modal, &full] {
        assert!(out.summary.surging.as_ref().unwrap().cycle_mean);
        assert_surges_at_the_first_mode_in_the_main_stage(out);
    }
}

#[test]
fn a_bad_engine_excitation_names_its_field() {
    let base = "format = \"driveline-scenario/1\"\nduration = 1.0\nstep = 1.0e-4\n[excitation]\n";
    let engine = example("engine_inline_four.toml");
    let err = |tail: &str| {
        Scenario::from_toml_str(&format!("{base}{tail}"), "bad.toml", None)
            .unwrap_err()
            .to_string()
    };
    let with =
        |throttle: &str| format!("engine = \"{}\"\nthrottle = {throttle}\n", engine.display());
    for (tail, message) in [
        (
            with("1.5"),
            "bad.toml: field 'excitation.throttle': 1.5: a throttle lies in [0, 1]",
        ),
        (
            with("[[0.0, 0.2], [1.0, -0.1]]"),
            "field 'excitation.throttle': -0.1: a throttle lies in [0, 1]",
        ),
        (
            with("[[0.5, 0.2], [0.2, 0.3]]"),
            "field 'excitation.throttle': times must increase (row 2)",
        ),
        (
            with("\"open\""),
            "field 'excitation.throttle': expected a number or a table [[time, throttle], ...]",
        ),
        (
            "throttle = 0.5\n".to_string(),
            "field 'excitation.throttle': a throttle needs an engine",
        ),
        (
            "engine = \"no-such-engine.toml\"\n".to_string(),
            "field 'excitation.engine': no-such-engine.toml: cannot read",
        ),
    ] {
        let m = err(&tail);
        assert!(m.contains(message), "{tail}: {m}");
    }
}
