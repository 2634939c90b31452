//! The engine as its own co-simulation unit (`Engine.fmu`, issue 20 use 4), and the engine
//! and driveline units coupled by a Gauss-Seidel master against the driveline with the engine
//! inside.

use driveline::engine::Engine;
use driveline::fmi::engine_unit::EngineUnit;
use driveline::fmi::slave::Slave;
use driveline::fmi::unit::{SlaveError, Unit};
use driveline::fmi::variables::VarType;
use driveline::io::EngineFile;
use driveline::model::Model;
use std::path::Path;

const ENGINE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/engine_inline_four.toml"
);

fn file_table() -> toml::Table {
    let text = std::fs::read_to_string(ENGINE).unwrap();
    EngineFile::table(&text, false, "engine_inline_four.toml").unwrap()
}

fn vr(unit: &dyn Unit, name: &str) -> u32 {
    unit.table()
        .by_name(name)
        .unwrap_or_else(|| panic!("no variable '{name}'"))
        .value_reference
}

fn get(unit: &mut dyn Unit, name: &str) -> f64 {
    let mut out = [0.0];
    let v = vr(unit, name);
    unit.get(&[v], &mut out, VarType::Real).unwrap();
    out[0]
}

fn set(unit: &mut dyn Unit, name: &str, x: f64) {
    let v = vr(unit, name);
    unit.set(&[v], &[x], VarType::Real).unwrap();
}

/// The unit's outputs are the engine model's at its inputs, bit for bit; the torque's time
/// derivative is `dT/dtheta speed`, which a central difference of the torque output over the
/// crank angle confirms; a parameter (the bore) set as a start value changes the engine, a bad
/// one is refused naming its field, and none may be set after initialization.
#[test]
fn the_engine_unit_outputs_the_engine_model() {
    let engine = Engine::new(EngineFile::from_path(Path::new(ENGINE)).unwrap());
    let mut unit = EngineUnit::new(file_table(), "engine_inline_four.toml").unwrap();
    let (speed, angle, throttle) = (2500.0 * std::f64::consts::PI / 30.0, 1.234, 0.6);
    set(&mut unit, "speed", speed);
    set(&mut unit, "crank_angle", angle);
    set(&mut unit, "throttle", throttle);
    assert!(unit.exit_initialization().unwrap().is_empty());
    let point = engine.operating_point(throttle, true);
    let torque = engine.torque(&point, angle, speed);
    assert_eq!(get(&mut unit, "torque").to_bits(), torque.total.to_bits());
    assert_eq!(
        get(&mut unit, "mean_torque").to_bits(),
        engine.mean_torque(&point, speed, 1.0).to_bits()
    );
    assert_eq!(
        get(&mut unit, "cylinder[3].pressure").to_bits(),
        engine.cylinder_pressure(&point, 2, angle).0.to_bits()
    );
    assert_eq!(
        get(&mut unit, "reciprocating_inertia").to_bits(),
        engine.mean_reciprocating_inertia().to_bits()
    );
    let mut derivative = [0.0];
    let torque_vr = vr(&unit, "torque");
    unit.get_output_derivatives(&[torque_vr], &[1], &mut derivative)
        .unwrap();
    let delta = 1e-6;
    let at = |unit: &mut EngineUnit, a: f64| {
        set(unit, "crank_angle", a);
        get(unit, "torque")
    };
    let central = (at(&mut unit, angle + delta) - at(&mut unit, angle - delta)) / (2.0 * delta);
    // The difference's error: the torque's third derivative times delta²/6 (below 1e-6 of
    // the slope here) plus its rounding, 1e-16 of the torque over delta.
    assert!(
        (derivative[0] - central * speed).abs() <= 1e-6 * (central * speed).abs(),
        "output derivative {} vs central difference {}",
        derivative[0],
        central * speed
    );
    let e = unit
        .get_output_derivatives(&[torque_vr], &[2], &mut derivative)
        .unwrap_err()
        .to_string();
    assert!(e.contains("maxOutputDerivativeOrder is 1"), "{e}");
    let bore = vr(&unit, "geometry.bore");
    assert!(matches!(
        unit.set(&[bore], &[0.09], VarType::Real),
        Err(SlaveError::NotSettable { .. })
    ));

    let mut bigger = EngineUnit::new(file_table(), "engine_inline_four.toml").unwrap();
    for (name, x) in [("speed", speed), ("crank_angle", 0.3), ("throttle", 1.0)] {
        set(&mut bigger, name, x);
    }
    let before = get(&mut bigger, "mean_torque");
    set(&mut bigger, "combustion.heat_per_cycle_full", 1200.0);
    bigger.exit_initialization().unwrap();
    let after = get(&mut bigger, "mean_torque");
    // The indicated work grows with the heat (at the same efficiency), by a fifth.
    assert!(after > 1.1 * before, "mean torque {before} -> {after} N.m");
    let mut bad = EngineUnit::new(file_table(), "engine_inline_four.toml").unwrap();
    set(&mut bad, "geometry.conrod", 0.01);
    let e = bad.exit_initialization().unwrap_err().to_string();
    assert!(
        e.contains("geometry.conrod = 0.01") && e.contains("conrod"),
        "{e}"
    );
}

/// The car with its loose gears in permanent contact (backlash 0): without impacts the
/// trajectories depend continuously on the coupling, so its error can be measured.
const LINEARIZED: [&str; 4] = [
    "mesh1.backlash",
    "mesh3.backlash",
    "mesh4.backlash",
    "mesh5.backlash",
];

const RPM: f64 = 2000.0;
const THROTTLE: f64 = 0.5;
const DURATION: f64 = 0.4;
/// The times the runs are compared at: a multiple of every communication step measured.
const SAMPLE: f64 = 8e-3;

/// The flywheel speed every [`SAMPLE`] of the driveline with the engine inside (the
/// monolithic reference: the engine torque at the end of every internal step).
fn monolithic() -> Vec<f64> {
    let engine = Engine::new(EngineFile::from_path(Path::new(ENGINE)).unwrap());
    let mut dl = Slave::with_engine(Model::default_model(), Some(engine));
    for name in LINEARIZED {
        set(&mut dl, name, 0.0);
    }
    set(&mut dl, "initial_rpm", RPM);
    set(&mut dl, "throttle", THROTTLE);
    dl.exit_initialization().unwrap();
    let mut out = Vec::new();
    let mut t = 0.0;
    for k in 1..=(DURATION / SAMPLE).round() as usize {
        dl.do_step(t, SAMPLE).unwrap();
        t = k as f64 * SAMPLE;
        out.push(get(&mut dl, "flywheel.speed"));
    }
    out
}

/// The same run by a Gauss-Seidel master over the two units at communication step `h`: at
/// each communication point the driveline's crank angle and speed go to the engine, its
/// torque (and, with `derivatives`, the torque's time derivative as the driveline's input
/// derivative) back. The driveline carries the engine's reciprocating inertia and starts under
/// its cycle-mean torque, as the engine inside does.
fn coupled(h: f64, derivatives: bool) -> Vec<f64> {
    let mut en = EngineUnit::new(file_table(), "engine_inline_four.toml").unwrap();
    let speed0 = RPM * std::f64::consts::PI / 30.0;
    set(&mut en, "speed", speed0);
    set(&mut en, "throttle", THROTTLE);
    en.exit_initialization().unwrap();
    let mut dl = Slave::new(Model::default_model());
    for name in LINEARIZED {
        set(&mut dl, name, 0.0);
    }
    let own = dl
        .table()
        .by_name("flywheel.inertia")
        .unwrap()
        .start
        .unwrap();
    set(
        &mut dl,
        "flywheel.inertia",
        own + get(&mut en, "reciprocating_inertia"),
    );
    set(&mut dl, "initial_rpm", RPM);
    set(&mut dl, "engine_torque", get(&mut en, "mean_torque"));
    dl.exit_initialization().unwrap();
    let (torque, torque_out) = (vr(&dl, "engine_torque"), vr(&en, "torque"));
    let per_sample = (SAMPLE / h).round() as usize;
    let mut out = Vec::new();
    let mut t = 0.0;
    for k in 0..(DURATION / SAMPLE).round() as usize * per_sample {
        let (angle, speed) = (
            get(&mut dl, "flywheel.angle"),
            get(&mut dl, "flywheel.speed"),
        );
        set(&mut en, "crank_angle", angle);
        set(&mut en, "speed", speed);
        set(&mut dl, "engine_torque", get(&mut en, "torque"));
        if derivatives {
            let mut rate = [0.0];
            en.get_output_derivatives(&[torque_out], &[1], &mut rate)
                .unwrap();
            dl.set_input_derivatives(&[torque], &[1], &rate).unwrap();
        }
        dl.do_step(t, h).unwrap();
        en.do_step(t, h).unwrap();
        t = (k + 1) as f64 * h;
        if (k + 1) % per_sample == 0 {
            out.push(get(&mut dl, "flywheel.speed"));
        }
    }
    out
}

/// The coupled run against the monolithic one, flywheel speed RMS error over the RMS of its
/// oscillation about the mean, at communication steps from 1e-3 to 1e-4 s (multiples of the
/// internal 1e-4 s; `--nocapture` prints the table of docs/engine.md). Over 8e-4, 4e-4 and
/// 2e-4 s the held torque is first order in the communication step (the error halves), with
/// the torque's derivative as input derivative second order (it falls by 3 or more); with it
/// the error is the smaller at every step.
#[test]
fn the_coupled_engine_converges_to_the_engine_inside() {
    let reference = monolithic();
    let mean = reference.iter().sum::<f64>() / reference.len() as f64;
    let swing =
        (reference.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / reference.len() as f64).sqrt();
    let error = |run: Vec<f64>| {
        assert_eq!(run.len(), reference.len());
        let sum: f64 = run
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).powi(2))
            .sum();
        (sum / run.len() as f64).sqrt() / swing
    };
    let steps = [1e-3, 8e-4, 5e-4, 4e-4, 2e-4, 1e-4];
    let held: Vec<f64> = steps.iter().map(|&h| error(coupled(h, false))).collect();
    let derived: Vec<f64> = steps.iter().map(|&h| error(coupled(h, true))).collect();
    println!("| communication step | held torque | with the torque's derivative |");
    for ((h, a), b) in steps.iter().zip(&held).zip(&derived) {
        println!("| {h:e} s | {a:.2e} | {b:.2e} |");
    }
    for (k, l) in [(1, 3), (3, 4)] {
        let (r_held, r_derived) = (held[k] / held[l], derived[k] / derived[l]);
        assert!(
            (1.6..=2.6).contains(&r_held),
            "held, {} -> {} s: ratio {r_held} ({held:?})",
            steps[k],
            steps[l]
        );
        assert!(
            r_derived >= 3.0,
            "with derivatives, {} -> {} s: ratio {r_derived} ({derived:?})",
            steps[k],
            steps[l]
        );
    }
    for k in 0..steps.len() {
        assert!(derived[k] < held[k], "{held:?} {derived:?}");
    }
}
