//! The driveline FMU with the engine model inside (issue 20, use 3): its `throttle` input, its
//! steps against the CLI's transient under the same engine, and its refusals.

use driveline::engine::Engine;
use driveline::fmi::slave::Slave;
use driveline::fmi::unit::Unit;
use driveline::fmi::variables::VarType;
use driveline::io::EngineFile;
use driveline::model::Model;
use driveline::transient::{self, Scenario};
use std::path::Path;

fn examples() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/examples"))
}

fn engine() -> Engine {
    Engine::new(EngineFile::from_path(&examples().join("engine_inline_four.toml")).unwrap())
}

fn vr(slave: &Slave, name: &str) -> u32 {
    slave.table().by_name(name).unwrap().value_reference
}

/// A slave of the default car with the engine inside at `rpm` and `throttle`, initialized.
fn slave(rpm: f64, throttle: f64) -> Slave {
    let mut s = Slave::with_engine(Model::default_model(), Some(engine()));
    let (rpm_vr, throttle_vr) = (vr(&s, "initial_rpm"), vr(&s, "throttle"));
    s.set(&[rpm_vr, throttle_vr], &[rpm, throttle], VarType::Real)
        .unwrap();
    assert_eq!(s.exit_initialization().unwrap(), vec![]);
    s
}

/// At a constant throttle the FMU's steps are the CLI's, bit for bit: the same engine law at
/// the end of each internal step, the same initial state under the cycle-mean torque, the same
/// reciprocating inertia on the flywheel, and a communication point whose inputs did not change
/// continues the torque the last step ended with. Bits, not a tolerance: the loose gears
/// rattle under the firing pulses, and that motion amplifies a difference of 1e-13 rad/s
/// (one rounding of the torque at a communication point) to 1e-2 rad/s within 50 ms.
#[test]
fn at_a_constant_throttle_the_fmu_steps_as_the_cli_transient() {
    let (rpm, throttle, duration): (f64, f64, f64) = (2000.0, 0.5, 0.5);
    let scenario = Scenario::from_toml_str(
        &format!(
            "format = \"driveline-scenario/1\"\nduration = {duration}\nstep = 1e-4\n\
             output_interval = 1e-3\ninitial_rpm = {rpm}\nmodal_damping = 0.06\n\
             [excitation]\nengine = \"engine_inline_four.toml\"\nthrottle = {throttle}\n"
        ),
        "constant_throttle.toml",
        Some(examples()),
    )
    .unwrap();
    let car = scenario.apply_to(&Model::default_model()).unwrap();
    let cli = transient::run(&car, &scenario, scenario.solver_options(), &mut |_| {})
        .unwrap()
        .recording;
    let cli_speed = cli.column("flywheel.speed").unwrap();
    let cli_wheel = cli.column("wheel_left.speed").unwrap();

    let mut fmu = slave(rpm, throttle);
    let (flywheel, wheel) = (vr(&fmu, "flywheel.speed"), vr(&fmu, "wheel_left.speed"));
    let mut out = [0.0; 2];
    for k in 0..(duration / 1e-3).round() as usize {
        fmu.get(&[flywheel, wheel], &mut out, VarType::Real)
            .unwrap();
        assert_eq!(
            (out[0].to_bits(), out[1].to_bits()),
            (cli_speed[k].to_bits(), cli_wheel[k].to_bits()),
            "t = {} s: FMU {out:?}, CLI [{}, {}] rad/s",
            k as f64 * 1e-3,
            cli_speed[k],
            cli_wheel[k]
        );
        fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    // The engine fires: order 2 at 2000 rpm is 67 Hz, a ripple in every 15 ms window.
    let ripple = cli_speed[200..]
        .windows(15)
        .map(|w| {
            let (lo, hi) = w
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
            hi - lo
        })
        .fold(f64::MAX, f64::min);
    assert!(ripple > 0.1, "firing ripple {ripple} rad/s");
}

/// Opening the throttle accelerates the car and a shortened rest step (a communication step
/// not a multiple of the internal step) under the engine is taken; the throttle is refused
/// outside [0, 1], naming itself.
#[test]
fn the_throttle_input_drives_the_car_and_is_checked() {
    let mut fmu = slave(2000.0, 0.1);
    let (throttle, vehicle) = (vr(&fmu, "throttle"), vr(&fmu, "vehicle.velocity"));
    let velocity = |s: &mut Slave| {
        let mut v = [0.0];
        s.get(&[vehicle], &mut v, VarType::Real).unwrap();
        v[0]
    };
    let start = velocity(&mut fmu);
    let mut t = 0.0;
    for _ in 0..200 {
        fmu.do_step(t, 1e-3).unwrap();
        t += 1e-3;
    }
    let idle_gain = velocity(&mut fmu) - start;
    fmu.set(&[throttle], &[0.8], VarType::Real).unwrap();
    let before = velocity(&mut fmu);
    for _ in 0..200 {
        fmu.do_step(t, 1.05e-3).unwrap();
        t += 1.05e-3;
    }
    let full_gain = velocity(&mut fmu) - before;
    assert!(
        full_gain > 5.0 * idle_gain.max(0.0) && full_gain > 0.1,
        "velocity gain over 0.2 s: {idle_gain} m/s at throttle 0.1, {full_gain} m/s at 0.8"
    );
    let e = fmu
        .set(&[throttle], &[1.5], VarType::Real)
        .unwrap_err()
        .to_string();
    assert!(e.contains("'throttle'") && e.contains("[0, 1]"), "{e}");
}

/// A scenario on a model that names its engine must name the engine it runs: no silent run
/// without it.
#[test]
fn a_scenario_on_a_model_with_an_engine_names_its_engine() {
    let mut car = Model::default_model();
    car.engine = Some("engine_inline_four.toml".into());
    let scenario = Scenario::from_toml_str(
        "format = \"driveline-scenario/1\"\nduration = 0.1\nstep = 1e-4\n\
         [excitation]\nmean_torque = 50.0\n",
        "no_engine.toml",
        None,
    )
    .unwrap();
    let e = scenario.apply_to(&car).unwrap_err().to_string();
    assert!(
        e.contains("no_engine.toml") && e.contains("excitation.engine") && e.contains("names"),
        "{e}"
    );
    let blank = driveline::model::DEFAULT_MODEL_TOML.replace(
        "name = \"compact_fwd_car\"",
        "name = \"compact_fwd_car\"\nengine = \" \"",
    );
    let e = Model::from_toml_str(&blank, "blank.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("blank.toml") && e.contains("'engine'"), "{e}");
}

/// A captured state continues bit for bit under the engine, through a throttle change after
/// the capture and through its serialized form, with the input derivatives set before it.
#[test]
fn a_restored_state_continues_bit_for_bit_under_the_engine() {
    let mut fmu = slave(2000.0, 0.3);
    let (throttle, flywheel) = (vr(&fmu, "throttle"), vr(&fmu, "flywheel.speed"));
    let mut t = 0.0;
    for _ in 0..50 {
        fmu.do_step(t, 1e-3).unwrap();
        t += 1e-3;
    }
    // Derivatives set before the capture belong to the state.
    fmu.set_input_derivatives(&[throttle], &[1], &[2.0])
        .unwrap();
    let state = fmu.snapshot();
    let run = |s: &mut Slave| {
        s.set(&[throttle], &[0.9], VarType::Real).unwrap();
        let mut speeds = Vec::new();
        let mut out = [0.0];
        for k in 0..30 {
            s.do_step(t + k as f64 * 1e-3, 1e-3).unwrap();
            s.get(&[flywheel], &mut out, VarType::Real).unwrap();
            speeds.push(out[0].to_bits());
        }
        speeds
    };
    let first = run(&mut fmu);
    fmu.restore(&state).unwrap();
    assert_eq!(run(&mut fmu), first, "restored in the same instance");
    let bytes = state.to_bytes();
    let mut other = slave(2000.0, 0.3);
    other
        .restore(&driveline::fmi::unit::SlaveState::from_bytes(&bytes).unwrap())
        .unwrap();
    assert_eq!(run(&mut other), first, "deserialized into another instance");
}

/// Input derivatives are accepted for the inputs only, of order 1 or 2 and finite; a refused
/// call changes nothing (the next step is the held one, bit for bit).
#[test]
fn input_derivatives_are_checked() {
    let mut a = slave(2000.0, 0.3);
    let mut b = slave(2000.0, 0.3);
    let (throttle, torque, flywheel) = (
        vr(&a, "throttle"),
        vr(&a, "engine_torque"),
        vr(&a, "flywheel.speed"),
    );
    for (vrs, orders, values, needle) in [
        (vec![throttle], vec![3], vec![1.0], "derivative order 3"),
        (vec![throttle], vec![0], vec![1.0], "derivative order 0"),
        (
            vec![flywheel],
            vec![1],
            vec![1.0],
            "only inputs have derivatives",
        ),
        (
            vec![torque, throttle],
            vec![1, 1],
            vec![5.0, f64::NAN],
            "not a finite",
        ),
        (
            vec![torque],
            vec![1, 2],
            vec![5.0],
            "1 value references, 2 orders",
        ),
    ] {
        let e = a
            .set_input_derivatives(&vrs, &orders, &values)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{e}");
    }
    let mut out = [[0.0], [0.0]];
    a.do_step(0.0, 1e-3).unwrap();
    b.do_step(0.0, 1e-3).unwrap();
    a.get(&[flywheel], &mut out[0], VarType::Real).unwrap();
    b.get(&[flywheel], &mut out[1], VarType::Real).unwrap();
    assert_eq!(out[0][0].to_bits(), out[1][0].to_bits());
    // A throttle derivative acts on the step it is set for, and only on it.
    a.set_input_derivatives(&[throttle], &[1], &[100.0])
        .unwrap();
    a.do_step(1e-3, 1e-3).unwrap();
    b.do_step(1e-3, 1e-3).unwrap();
    a.get(&[flywheel], &mut out[0], VarType::Real).unwrap();
    b.get(&[flywheel], &mut out[1], VarType::Real).unwrap();
    assert!(
        out[0][0] > out[1][0],
        "{out:?}: the opening throttle accelerates"
    );
}
