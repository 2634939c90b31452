//! The longitudinal vehicle (slip tyres, body, load transfer) and its file: the steady state
//! against the inverse of the Magic Formula, the standstill start, the power balance, and the
//! file's validation.

use driveline::io::VehicleFile;
use driveline::vehicle::{Vehicle, WHEELS};

/// Driven front wheels held at a constant speed: the car settles where the front tyres'
/// force balances drag and rolling resistance, computed here from the file's values at the
/// settled speed (drag at the centre of gravity moving load to the rear, the undriven rear
/// wheels free of force), at the slip the inverse of the formula gives for that force per
/// unit of the front load, which is the kinematic slip.
#[test]
fn steady_drive_settles_at_the_slip_that_balances_the_resistances() {
    let spec = VehicleFile::default_vehicle().spec;
    let mut car = Vehicle::new(spec, 20.0);
    let omega = 20.5 / spec.front.tyre.radius;
    for _ in 0..20_000 {
        car.advance(1e-3, [omega; WHEELS], [omega; WHEELS], 0.0);
    }
    let s = *car.state();
    assert!(car.forces(&s, 0.0).acceleration.abs() < 1e-6);
    let v = s.velocity;
    let (weight, l) = (spec.mass * spec.gravity, spec.wheelbase);
    let drag = 0.5 * spec.air_density * spec.drag_area * v * v;
    let moved = spec.cg_height / l * drag;
    let front = weight * (l - spec.cg_to_front) / l - moved;
    let rear = weight * spec.cg_to_front / l + moved;
    let rolling =
        spec.front.tyre.rolling_resistance * front + spec.rear.tyre.rolling_resistance * rear;
    let formula = spec.front.tyre.formula;
    let kappa = formula.slip_of((drag + rolling) / front).unwrap();
    let rolled = (omega * spec.front.tyre.radius - v) / v;
    eprintln!(
        "v {v} m/s, slip {} (formula {kappa}, kinematic {rolled})",
        s.slip[0]
    );
    // The settled state's residual acceleration (< 1e-6 m/s²) leaves a force error of
    // m 1e-6 N, 3e-9 of the force.
    assert!((s.slip[0] / kappa - 1.0).abs() < 1e-7);
    assert!((s.slip[0] - rolled).abs() < 1e-9 * rolled);
}

/// From standstill, the driven wheels spun up far faster than the tyres can follow (0 -> 30
/// rad/s in 0.3 s): the car starts without a singular value (the slip's equation has no
/// division by the speed), its acceleration rises to the front tyres' grip with the load
/// transfer (`mu g b / (L + mu h)`, rolling resistance aside) and not above it, and after
/// the wheels are held it ends rolling at their speed less a slip below 1 %.
#[test]
fn the_standstill_start_is_regular_and_bounded_by_the_grip() {
    let spec = VehicleFile::default_vehicle().spec;
    let mut car = Vehicle::new(spec, 0.0);
    let mu = spec.front.tyre.formula.friction;
    let b = spec.wheelbase - spec.cg_to_front;
    let grip = mu * spec.gravity * b / (spec.wheelbase + mu * spec.cg_height);
    let mut fastest: f64 = 0.0;
    let w = |t: f64| 30.0 * (t / 0.3).min(1.0);
    for k in 0..8000 {
        let t = k as f64 * 1e-3;
        car.advance(1e-3, [w(t); WHEELS], [w(t + 1e-3); WHEELS], 0.0);
        let s = car.state();
        assert!(s.velocity.is_finite() && s.slip.iter().all(|x| x.is_finite()));
        fastest = fastest.max(car.forces(s, 0.0).acceleration);
    }
    eprintln!("largest acceleration {fastest} m/s², grip {grip} m/s²");
    assert!(fastest <= grip && fastest > 0.95 * grip);
    let s = car.state();
    let rolled = 30.0 * spec.front.tyre.radius;
    assert!(
        s.velocity < rolled && s.velocity > 0.99 * rolled,
        "{} m/s",
        s.velocity
    );
    assert!(s.slip[0] > 0.0 && s.slip[0] < 0.01, "slip {}", s.slip[0]);
}

/// The power the driven wheels give (the tyres' reaction torque times their speed) is the
/// body's and the undriven wheels' kinetic energy and the drag's, rolling resistance's and
/// slip's losses (the force times the slip velocity, which holds the contact patch's energy
/// too). The balance holds for any tyre law: what it checks is that the integration moves
/// the state as the forces say (the load transfer's acceleration included), to the
/// trapezoidal rule's error on the sampled powers.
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
        message("curvature = 0.3", "curvature = 1.0"),
        "car.toml: field 'front.tyre.curvature': 1: must be below 1 (from 1 on the force has no peak)"
    );
    assert_eq!(
        message("driven = true", "driven = false\nwheel_inertia = 0.9"),
        "car.toml: field 'front.driven': no axle is driven (nor rear.driven)"
    );
    assert_eq!(
        message("driven = true", "driven = true\nwheel_inertia = 1.0"),
        "car.toml: field 'front.wheel_inertia': a driven axle's wheels are the driveline model's: give none here"
    );
    assert!(message("cg_height = 0.55", "cg_height = 1.2").starts_with(
        "car.toml: field 'cg_height': 1.2: with the tyres' friction the load transfer"
    ));
    let unknown = message("mass = 1270.0", "mass = 1270.0\nmas = 3.0");
    assert!(
        unknown.starts_with("car.toml: line ") && unknown.contains("mas"),
        "{unknown}"
    );
}

/// The vehicle FMU's unit steps the vehicle as the layer does, bit for bit: held wheel speeds
/// and, with FMI 2 input derivatives, speeds going linearly over the step; its outputs are the
/// forces at the inputs as they are; bad values are refused naming the variable.
#[test]
fn the_vehicle_fmu_is_the_vehicle() {
    use driveline::fmi::unit::Unit;
    use driveline::fmi::variables::VarType;
    use driveline::fmi::vehicle_unit::VehicleUnit;
    use driveline::io::vehicle_file::DEFAULT_VEHICLE_TOML;
    let table = VehicleFile::table(DEFAULT_VEHICLE_TOML, "v.toml").unwrap();
    let mut unit = VehicleUnit::new(table, "v.toml").unwrap();
    let vr =
        |unit: &VehicleUnit, name: &str| unit.table().by_name(name).expect(name).value_reference;
    let (left, right, grade, v0) = (
        vr(&unit, "front_left.speed"),
        vr(&unit, "front_right.speed"),
        vr(&unit, "grade"),
        vr(&unit, "initial_velocity"),
    );
    let outputs = [
        vr(&unit, "front_left.torque"),
        vr(&unit, "front_left.slip"),
        vr(&unit, "rear_right.speed"),
        vr(&unit, "vehicle.velocity"),
        vr(&unit, "vehicle.position"),
    ];
    unit.set(&[v0, grade], &[5.0, 0.03], VarType::Real).unwrap();
    let e = unit
        .set(&[grade], &[2.0], VarType::Real)
        .unwrap_err()
        .to_string();
    assert!(e.contains("'grade' = 2") && e.contains("pi/2"), "{e}");
    let mass = vr(&unit, "mass");
    unit.set(&[mass], &[-1.0], VarType::Real).unwrap();
    let e = unit.exit_initialization().unwrap_err().to_string();
    assert!(e.contains("mass = -1") && e.contains("'mass'"), "{e}");
    unit.set(&[mass], &[1270.0], VarType::Real).unwrap();
    unit.exit_initialization().unwrap();
    for (vrs, orders, message) in [
        (
            vec![left],
            vec![1, 1],
            "1 value references, 2 orders and 1 values",
        ),
        (vec![left], vec![2], "derivative order 2"),
        (
            vec![grade],
            vec![1],
            "only the wheel speeds have derivatives",
        ),
    ] {
        let values = vec![1.0; vrs.len()];
        let e = unit
            .set_input_derivatives(&vrs, &orders, &values)
            .unwrap_err()
            .to_string();
        assert!(e.contains(message), "{e}");
    }
    let spec = VehicleFile::default_vehicle().spec;
    let mut car = Vehicle::new(spec, 5.0);
    let h = 1e-3;
    for k in 0..200 {
        let t = k as f64 * h;
        let speed = 5.0 / 0.287 * (1.0 + 0.05 * (t / 0.2).min(1.0)) + 3.0 * t;
        let slope = 3.0;
        unit.set(&[left, right], &[speed, speed], VarType::Real)
            .unwrap();
        let to = if k % 2 == 0 {
            speed
        } else {
            unit.set_input_derivatives(&[left, right], &[1, 1], &[slope, slope])
                .unwrap();
            speed + slope * h
        };
        unit.do_step(t, h).unwrap();
        car.advance(h, [speed; WHEELS], [to; WHEELS], 0.03);
        let mut out = [0.0; 5];
        unit.get(&outputs, &mut out, VarType::Real).unwrap();
        let at = car.state_at([speed; WHEELS]);
        let forces = car.forces(&at, 0.03);
        let expected = [
            -forces.fx[0] * spec.front.tyre.radius,
            at.slip[0],
            at.wheel_speed[3],
            at.velocity,
            at.position,
        ];
        assert_eq!(
            out.map(f64::to_bits),
            expected.map(f64::to_bits),
            "step {k}"
        );
    }
    // The car drives: its front tyres push it forward up the grade.
    let mut out = [0.0; 5];
    unit.get(&outputs, &mut out, VarType::Real).unwrap();
    assert!(out[0] < 0.0 && out[1] > 0.0 && out[3] > 5.0, "{out:?}");
}
