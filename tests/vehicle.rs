//! The longitudinal vehicle (slip tyres, body, load transfer) and its file: the steady state
//! against the inverse of the Magic Formula, the standstill start, the power balance, and the
//! file's validation.

use driveline::io::VehicleFile;
use driveline::vehicle::{Vehicle, WHEELS};

/// Driven front wheels held at a constant speed: the car settles where the front tyres'
/// force balances drag and rolling resistance, at the slip the inverse of the formula gives
/// for that force per unit load.
#[test]
fn steady_drive_settles_at_the_slip_that_balances_the_resistances() {
    let spec = VehicleFile::default_vehicle().spec;
    let mut car = Vehicle::new(spec, 20.0);
    let omega = 20.5 / spec.front.tyre.radius;
    for _ in 0..20_000 {
        car.advance(1e-3, [omega; WHEELS], [omega; WHEELS], 0.0);
    }
    let s = *car.state();
    let f = car.forces(&s, 0.0);
    assert!(f.acceleration.abs() < 1e-6, "settled: {}", f.acceleration);
    let resist = f.drag + f.rolling - f.fx[2] - f.fx[3];
    let front_load = f.fz[0] + f.fz[1];
    let kappa = spec
        .front
        .tyre
        .formula
        .slip_of(resist / front_load)
        .unwrap();
    let rolled = (omega * spec.front.tyre.radius - s.velocity) / s.velocity;
    eprintln!(
        "v {} m/s, slip {} (formula {kappa}, kinematic {rolled})",
        s.velocity, s.slip[0]
    );
    assert!((s.slip[0] - kappa).abs() < 1e-9 * kappa.abs().max(1e-3) + 1e-12);
    assert!((s.slip[0] - rolled).abs() < 1e-9);
}

/// From standstill, the driven wheels spun up to 10 rad/s in 1 s: the car starts without
/// a singular value (the slip's equation has no division by the speed), its acceleration
/// stays below what the front tyres' friction allows, and it ends rolling at the wheels'
/// speed less the small slip that carries the resistances.
#[test]
fn the_standstill_start_is_regular() {
    let spec = VehicleFile::default_vehicle().spec;
    let mut car = Vehicle::new(spec, 0.0);
    let front_share = (spec.wheelbase - spec.cg_to_front) / spec.wheelbase;
    let grip = spec.front.tyre.formula.friction * spec.gravity * front_share;
    let mut fastest: f64 = 0.0;
    let w = |t: f64| 10.0 * t.min(1.0);
    for k in 0..3000 {
        let t = k as f64 * 1e-3;
        car.advance(1e-3, [w(t); WHEELS], [w(t + 1e-3); WHEELS], 0.0);
        let s = car.state();
        assert!(s.velocity.is_finite() && s.slip.iter().all(|x| x.is_finite()));
        fastest = fastest.max(car.forces(s, 0.0).acceleration.abs());
    }
    assert!(
        fastest < grip,
        "acceleration {fastest} m/s² within the grip {grip}"
    );
    let s = car.state();
    let rolled = 10.0 * spec.front.tyre.radius;
    assert!(
        s.velocity < rolled && s.velocity > 0.99 * rolled,
        "{} m/s",
        s.velocity
    );
    assert!(s.slip[0] > 0.0 && s.slip[0] < 0.01, "slip {}", s.slip[0]);
}

/// The power the driven wheels give (the tyres' reaction torque times their speed) is the
/// body's and the undriven wheels' kinetic energy, the drag's, rolling resistance's and
/// slip's losses and the energy in the tyres' deflection, to the integration's error.
#[test]
fn the_power_balances() {
    let spec = VehicleFile::default_vehicle().spec;
    let mut car = Vehicle::new(spec, 5.0);
    let (h, n) = (1e-4, 30_000);
    let kinetic = |c: &Vehicle| {
        let s = c.state();
        0.5 * spec.mass * s.velocity * s.velocity
            + 0.5 * spec.rear.wheel_inertia * (s.wheel_speed[2].powi(2) + s.wheel_speed[3].powi(2))
    };
    let e0 = kinetic(&car);
    let (mut input, mut lost) = (0.0, 0.0);
    let power = |c: &Vehicle, omega: f64| {
        let s = c.state();
        let f = c.forces(s, 0.0);
        let r = spec.front.tyre.radius;
        let wheel_in = (f.fx[0] + f.fx[1]) * r * omega;
        let resist = (f.drag + f.rolling) * s.velocity;
        // Slip: each tyre's force times its slip velocity (the driven and undriven ones).
        let slip: f64 = (0..WHEELS)
            .map(|w| f.fx[w] * (s.wheel_speed[w] * r - s.velocity))
            .sum();
        (wheel_in, resist + slip)
    };
    let omega = |t: f64| 5.0 / spec.front.tyre.radius * (1.0 + 0.5 * t);
    for k in 0..n {
        let t = k as f64 * h;
        let (p0, l0) = power(&car, omega(t));
        car.advance(h, [omega(t); WHEELS], [omega(t + h); WHEELS], 0.0);
        let (p1, l1) = power(&car, omega(t + h));
        input += 0.5 * h * (p0 + p1);
        lost += 0.5 * h * (l0 + l1);
    }
    let gained = kinetic(&car) - e0;
    eprintln!("input {input} J, kinetic {gained} J, lost {lost} J");
    // The trapezoidal rule's error over the samples, T h² max|P''| / 12, is below 1e-9 of
    // the input here; RK4's own error is smaller still.
    assert!((input - gained - lost).abs() < 1e-8 * input);
}

#[test]
fn the_example_vehicle_reads_and_bad_values_are_named() {
    let example = VehicleFile::default_vehicle();
    assert_eq!(example.name, "compact_fwd_car");
    assert!(example.spec.front.driven && !example.spec.rear.driven);
    let text = driveline::io::vehicle_file::DEFAULT_VEHICLE_TOML;
    let message = |from: &str, to: &str| {
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text, "{from}");
        VehicleFile::from_toml_str(&bad, "car.toml")
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        message(
            "format = \"vehicle-model/1\"",
            "format = \"vehicle-model/9\""
        ),
        "car.toml: field 'format': expected \"vehicle-model/1\", found \"vehicle-model/9\""
    );
    assert_eq!(
        message("radius = 0.287", "radius = -0.287"),
        "car.toml: field 'front.tyre.radius': -0.287: must be positive and finite"
    );
    assert_eq!(
        message("cg_to_front = 0.98", "cg_to_front = 3.0"),
        "car.toml: field 'cg_to_front': 3: must lie between the axles (0, wheelbase = 2.58)"
    );
    assert_eq!(
        message("curvature = 0.3", "curvature = 1.5"),
        "car.toml: field 'front.tyre.curvature': 1.5: must be at most 1 (E > 1 bends the curve back)"
    );
    assert_eq!(
        message("driven = true", "driven = false"),
        "car.toml: field 'front.driven': no axle is driven"
    );
    let unknown = message("mass = 1270.0", "mass = 1270.0\nmas = 3.0");
    assert!(
        unknown.starts_with("car.toml: line ") && unknown.contains("mas"),
        "{unknown}"
    );
}
