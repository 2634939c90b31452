//! The excitation enters each step at its end, as the trapezoidal rule of the
//! average-acceleration scheme takes every force: a torque table at the step's end time and an
//! engine order at the crank angle the step reaches (iterated with it). Both integrate to
//! second order in the step: halving it from 4e-4 to 5e-5 s divides the error against a run
//! at a 16x smaller step by 4 each time, with both solvers, on a linear chain under a torque
//! ramp and on a clutch damper with hysteresis under an engine order.

use driveline::model::Model;
use driveline::transient::{self, Scenario, Simulator, SolverKind};

/// Four inertias, three spring-dampers.
const CHAIN: &str = r#"
format = "driveline-model/1"
name = "chain4"
input = "engine"
[[node]]
name = "engine"
inertia = 0.1
[[node]]
name = "hub"
inertia = 0.01
[[node]]
name = "gear"
inertia = 0.05
[[node]]
name = "load"
inertia = 0.5
[[element]]
type = "spring"
name = "k1"
nodes = ["engine", "hub"]
stiffness = 500.0
damping = 0.2
[[element]]
type = "spring"
name = "k2"
nodes = ["hub", "gear"]
stiffness = 2000.0
damping = 0.5
[[element]]
type = "spring"
name = "k3"
nodes = ["gear", "load"]
stiffness = 5000.0
damping = 1.0
"#;

/// A flywheel on a clutch damper with smoothed dry-friction hysteresis, a hub and a load: the
/// loaded damper stays in its first drive stage (deflection about 0.08 rad of 0.5).
const CLUTCH: &str = r#"
format = "driveline-model/1"
name = "clutch_rig"
input = "flywheel"
[[node]]
name = "flywheel"
inertia = 0.15
[[node]]
name = "hub"
inertia = 0.005
[[node]]
name = "load"
inertia = 1.0
[[element]]
type = "clutch_damper"
name = "clutch"
nodes = ["flywheel", "hub"]
drive = [ { until = 0.5, stiffness = 300.0, hysteresis = 10.0 } ]
coast = [ { until = 0.5, stiffness = 300.0, hysteresis = 10.0 } ]
preload_drive = 4.0
preload_coast = 3.0
smoothing = 100.0
[[element]]
type = "spring"
name = "shaft"
nodes = ["hub", "load"]
stiffness = 2000.0
damping = 0.5
"#;

/// Every node's speed every 2 ms of 0.2 s of `scenario_tail` (an `[excitation]` table) on
/// `model` at `step`.
fn speeds(model: &str, solver: SolverKind, step: f64, excitation: &str) -> (Vec<f64>, u64) {
    let model = Model::from_toml_str(model, "model.toml").unwrap();
    let solver = match solver {
        SolverKind::PseudoModal => "pseudo-modal",
        SolverKind::Full => "full",
    };
    let text = format!(
        "format = \"driveline-scenario/1\"\nduration = 0.2\nstep = {step:e}\noutput_interval = 2.0e-3\ninitial_rpm = 1000.0\nsolver = \"{solver}\"\nmodal_damping = 0.02\n{excitation}"
    );
    let scenario = Scenario::from_toml_str(&text, "scenario.toml", None).unwrap();
    let model = scenario.apply_to(&model).unwrap();
    let out = transient::run(&model, &scenario, scenario.solver_options(), &mut |_| {}).unwrap();
    let rec = &out.recording;
    let columns: Vec<usize> = (0..rec.columns.len())
        .filter(|&c| rec.columns[c].ends_with(".speed"))
        .collect();
    let values = rec
        .rows
        .iter()
        .flat_map(|row| columns.iter().map(|&c| row[c]))
        .collect();
    let switches = out.summary.configuration_switches;
    (values, switches)
}

/// The RMS differences to the reference at the steps 4e-4, 2e-4, 1e-4, 5e-5 s, and their
/// ratios on each halving; asserts 4 ± 0.5 (second order; the reference at 5e-5/16 s biases
/// the last ratio by at most (1/16)² of it).
fn assert_second_order(model: &str, excitation: &str, what: &str) {
    assert_second_order_from(4e-4, model, excitation, what);
}

/// [`assert_second_order`] over the four steps from `coarsest` down, halved.
fn assert_second_order_from(coarsest: f64, model: &str, excitation: &str, what: &str) {
    let steps = [coarsest, coarsest / 2.0, coarsest / 4.0, coarsest / 8.0];
    for solver in [SolverKind::PseudoModal, SolverKind::Full] {
        let (reference, switches) = speeds(model, solver, steps[3] / 16.0, excitation);
        assert_eq!(switches, 0, "{what}: the configuration must not change");
        let error = |step: f64| {
            let (run, _) = speeds(model, solver, step, excitation);
            assert_eq!(run.len(), reference.len());
            let sum: f64 = run
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            (sum / run.len() as f64).sqrt()
        };
        let errors: Vec<f64> = steps.into_iter().map(error).collect();
        let ratios: Vec<f64> = errors.windows(2).map(|w| w[0] / w[1]).collect();
        let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
        eprintln!("{what}, {solver:?}: RMS errors {shown:?}, ratios {ratios:.3?}");
        for r in ratios {
            assert!((r - 4.0).abs() <= 0.5, "{what}, {solver:?}: ratio {r}");
        }
    }
}

#[test]
fn a_torque_table_integrates_to_second_order() {
    // A ramp of 100 N·m over 50 ms (its corners on every step's grid).
    assert_second_order(
        CHAIN,
        "[excitation]\nmean_torque = [[0.0, 0.0], [0.05, 100.0]]\n",
        "ramp on a 4-inertia chain",
    );
}

#[test]
fn an_engine_order_integrates_to_second_order() {
    // Order 2 at 1000 rpm: 33 Hz, 40 N·m around 30 N·m.
    assert_second_order(
        CLUTCH,
        "[excitation]\nmean_torque = 30.0\norders = [ { order = 2.0, amplitude = 40.0, phase = 0.3 } ]\n",
        "engine order on a clutch damper",
    );
}

/// The crank angle's reference: at t = 0 the input node is at `initial_angle` whatever the
/// torque deflects, an order's phase refers to it (the CSV's first row), and every other angle
/// follows from the quasi-static deflection relative to it (the same at either angle).
#[test]
fn the_input_node_starts_at_the_initial_angle() {
    let car =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/compact_fwd_car.toml");
    let car = Model::from_path(&car).unwrap();
    let (order, amplitude, phase) = (2.0, 20.0, 0.4);
    for mean in [0.0, 80.0, -50.0] {
        let mut relative = Vec::new();
        for initial_angle in [0.0, 1.3] {
            let text = format!(
                "format = \"driveline-scenario/1\"\nduration = 1.0e-3\nstep = 1.0e-4\noutput_interval = 1.0e-4\ninitial_rpm = 2000.0\ninitial_angle = {initial_angle:e}\n[excitation]\nmean_torque = {mean:e}\norders = [ {{ order = {order:e}, amplitude = {amplitude:e}, phase = {phase:e} }} ]\n"
            );
            let scenario = Scenario::from_toml_str(&text, "scenario.toml", None).unwrap();
            let model = scenario.apply_to(&car).unwrap();
            let out =
                transient::run(&model, &scenario, scenario.solver_options(), &mut |_| {}).unwrap();
            let rec = &out.recording;
            let first = |name: &str| rec.column(name).unwrap()[0];
            assert_eq!(first("time"), 0.0);
            assert!(
                (first("flywheel.angle") - initial_angle).abs() <= 1e-12,
                "{mean} N·m, {initial_angle} rad: angle {}",
                first("flywheel.angle")
            );
            let expected = mean + amplitude * (order * initial_angle + phase).sin();
            assert!(
                (first("engine.torque") - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
                "{mean} N·m, {initial_angle} rad: torque {} vs {expected}",
                first("engine.torque")
            );
            // Every angle less the crank's share of the rigid-body motion (the speeds of the
            // initial state are rigid: node d turns speed(d) / speed(input) as fast).
            let mut sim = Simulator::new(&model, scenario.solver_options()).unwrap();
            sim.initialize_at(2000.0, mean, initial_angle).unwrap();
            let input = sim.assembly().input_node();
            assert!((sim.angle(input) - initial_angle).abs() <= 1e-12);
            let ratio = |d| sim.speed(d) / sim.speed(input);
            relative.push(
                sim.assembly()
                    .nodes()
                    .map(|d| sim.angle(d) - ratio(d) * sim.angle(input))
                    .collect::<Vec<f64>>(),
            );
        }
        for (a, b) in relative[0].iter().zip(&relative[1]) {
            assert!(
                (a - b).abs() <= 1e-9 * (1.0 + a.abs()),
                "{mean} N·m: {a} vs {b}"
            );
        }
    }
}

/// The example engine (examples/engine_inline_four.toml) at a constant throttle.
fn engine_excitation(throttle: f64) -> String {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/engine_inline_four.toml");
    format!(
        "[excitation]\nengine = \"{}\"\nthrottle = {throttle}\n",
        file.display()
    )
}

#[test]
fn the_engine_model_integrates_to_second_order() {
    // Four cylinders at 1000 rpm and throttle 0.3: about 55 N·m mean, a gas torque of some
    // ±150 N·m at order 2 with kinks at the dead centres, on the clutch damper's drive stage.
    // From 2e-4 s: a step of 4e-4 s spans 2.4° of crank, a twentieth of the heat release,
    // before the error's asymptotic range (its first ratio is 5.2).
    assert_second_order_from(
        2e-4,
        CLUTCH,
        &engine_excitation(0.3),
        "engine model on a clutch damper",
    );
}

/// The recorded engine torque is the engine's at the crank angle and speed recorded with it,
/// and the crank carries the reciprocating masses' mean inertia.
#[test]
fn the_engine_torque_is_the_engines_at_the_recorded_crank_state() {
    let text = format!(
        "format = \"driveline-scenario/1\"\nduration = 0.05\nstep = 1e-4\ninitial_rpm = 1500.0\n{}",
        engine_excitation(0.5)
    );
    let scenario = Scenario::from_toml_str(&text, "scenario.toml", None).unwrap();
    let bare = Model::from_toml_str(CLUTCH, "model.toml").unwrap();
    let model = scenario.apply_to(&bare).unwrap();
    let drive = scenario.excitation.engine.as_ref().unwrap();
    let added = model.nodes[0].inertia.unwrap() - bare.nodes[0].inertia.unwrap();
    let g = &drive.engine.spec().geometry;
    // m r² (1/2 + lambda²/8 + ...) per cylinder: within lambda⁴ of the leading terms.
    let (r, lambda) = (0.5 * g.stroke, 0.5 * g.stroke / g.conrod);
    let leading = 4.0 * g.reciprocating_mass * r * r * (0.5 + lambda * lambda / 8.0);
    assert!(
        (added - leading).abs() < lambda.powi(4) * leading,
        "{added} vs {leading}"
    );
    let out = transient::run(&model, &scenario, scenario.solver_options(), &mut |_| {}).unwrap();
    let rec = &out.recording;
    let column = |name: &str| rec.columns.iter().position(|c| c == name).unwrap();
    let (time, speed, angle, torque) = (
        column("time"),
        column("flywheel.speed"),
        column("flywheel.angle"),
        column("engine.torque"),
    );
    let mut range = (f64::INFINITY, f64::NEG_INFINITY);
    for row in &rec.rows {
        let expected = drive.torque(row[time], row[angle], row[speed]);
        // The step's iteration stops within 1e-12 of the torque's scale (some 1.5e3 N·m).
        assert!(
            (row[torque] - expected).abs() < 1e-8,
            "t = {}: {} vs {expected}",
            row[time],
            row[torque]
        );
        range = (range.0.min(expected), range.1.max(expected));
    }
    assert!(
        range.1 - range.0 > 100.0,
        "the gas torque pulses: {range:?}"
    );
}

/// A torque law stiffer in the crank angle than the step's iteration can follow: `T = -K
/// angle`, whose fixed point contracts by `K h² / (4 J)`, here 25 (K = 1e9 N·m/rad, h = 1e-4
/// s, J = 0.1 kg·m²): the step fails with the error that names its time and the residual, and
/// leaves the simulator where it was.
#[test]
fn a_law_too_stiff_for_the_step_is_refused_with_its_residual() {
    struct Stiff;
    impl driveline::transient::TorqueLaw for Stiff {
        fn torque(&self, _t: f64, angle: f64, _speed: f64) -> f64 {
            -1e9 * (angle - 0.01)
        }
        fn magnitude(&self, _t: f64) -> f64 {
            1e7
        }
        fn depends_on_state(&self) -> bool {
            true
        }
    }
    let model = Model::from_toml_str(CHAIN, "model.toml").unwrap();
    let mut sim = Simulator::new(&model, driveline::transient::SolverOptions::default()).unwrap();
    sim.initialize(1000.0, 0.0).unwrap();
    let first = sim.assembly().input_node();
    let (time, angle) = (sim.time(), sim.angle(first));
    let error = sim.step_with(&Stiff).unwrap_err();
    let message = error.to_string();
    assert!(
        matches!(
            error,
            driveline::transient::TransientError::ExcitationNoConvergence { iterations: 8, .. }
        ),
        "{message}"
    );
    assert!(
        message.contains("0.0001"),
        "names the step's end time: {message}"
    );
    assert_eq!((sim.time(), sim.angle(first)), (time, angle));
}

/// The FMU's input derivatives (FMI 2 `fmi2SetRealInputDerivatives`): a master that gives the
/// engine torque's first (and second) time derivative at each communication point has the
/// FMU expand the input over the step, `u + u' s (+ u'' s²/2)`, taken at the end of every
/// internal step. Against the same chain driven by the exact torque at the end of every
/// internal step (the same internal step, 1e-4 s, so that only the input's representation
/// differs), over communication steps of 8e-4, 4e-4 and 2e-4 s: held, the error halves with
/// the step (first order); with the first derivative it falls by 4 (the expansion's error,
/// u'' s²/2, is second order), with the second by 8; each is smaller than the one before at
/// every step.
#[test]
fn input_derivatives_raise_the_order_of_the_coupling() {
    use driveline::fmi::slave::Slave;
    use driveline::fmi::unit::Unit;
    use driveline::fmi::variables::VarType;
    use driveline::transient::{SolverOptions, TorqueLaw};
    let model = Model::from_toml_str(CHAIN, "chain4.toml").unwrap();
    const OMEGA: f64 = 2.0 * std::f64::consts::PI * 8.0;
    let u: [fn(f64) -> f64; 3] = [
        |t| 50.0 + 30.0 * (OMEGA * t).sin(),
        |t| 30.0 * OMEGA * (OMEGA * t).cos(),
        |t| -30.0 * OMEGA * OMEGA * (OMEGA * t).sin(),
    ];
    struct Exact<'a>(&'a dyn Fn(f64) -> f64);
    impl TorqueLaw for Exact<'_> {
        fn torque(&self, t: f64, _: f64, _: f64) -> f64 {
            (self.0)(t)
        }
        fn magnitude(&self, _: f64) -> f64 {
            80.0
        }
        fn depends_on_state(&self) -> bool {
            false
        }
    }
    let (duration, sample): (f64, f64) = (0.4, 1.6e-3);
    let samples = (duration / sample).round() as usize;
    let mut reference = Simulator::new(&model, SolverOptions::default()).unwrap();
    reference.initialize(1000.0, u[0](0.0)).unwrap();
    let per_sample = (sample / 1e-4).round() as usize;
    let mut expected = Vec::with_capacity(samples);
    for _ in 0..samples {
        for _ in 0..per_sample {
            reference.step_with(&Exact(&u[0])).unwrap();
        }
        expected.push(reference.speed(reference.assembly().input_node()));
    }
    let run = |h: f64, order: usize| {
        let mut fmu = Slave::new(model.clone());
        let vr = |n: &str| fmu.table().by_name(n).unwrap().value_reference;
        let (torque, rpm, speed) = (vr("engine_torque"), vr("initial_rpm"), vr("engine.speed"));
        fmu.set(&[rpm, torque], &[1000.0, u[0](0.0)], VarType::Real)
            .unwrap();
        fmu.exit_initialization().unwrap();
        let per = (sample / h).round() as usize;
        let mut sum = 0.0;
        let mut out = [0.0];
        for (i, want) in expected.iter().enumerate() {
            for j in 0..per {
                let t = (i * per + j) as f64 * h;
                fmu.set(&[torque], &[u[0](t)], VarType::Real).unwrap();
                let orders: Vec<i32> = (1..=order as i32).collect();
                let values: Vec<f64> = (1..=order).map(|k| u[k](t)).collect();
                fmu.set_input_derivatives(&vec![torque; order], &orders, &values)
                    .unwrap();
                fmu.do_step(t, h).unwrap();
            }
            fmu.get(&[speed], &mut out, VarType::Real).unwrap();
            sum += (out[0] - want).powi(2);
        }
        (sum / samples as f64).sqrt()
    };
    let steps = [8e-4, 4e-4, 2e-4];
    let errors: Vec<[f64; 3]> = steps
        .iter()
        .map(|&h| [run(h, 0), run(h, 1), run(h, 2)])
        .collect();
    for (k, (lo, hi)) in [(1.7, 2.3), (3.0, 5.0), (6.0, 10.0)]
        .into_iter()
        .enumerate()
    {
        for pair in errors.windows(2) {
            let ratio = pair[0][k] / pair[1][k];
            assert!(
                (lo..=hi).contains(&ratio),
                "derivative order {k}: error ratio {ratio} on halving the step, expected {lo}..{hi} ({errors:?})"
            );
        }
    }
    for e in &errors {
        assert!(e[0] > e[1] && e[1] > e[2], "{errors:?}");
    }
}
