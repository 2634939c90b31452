//! A clutch damper whose torque lies in its preload band is held at zero deflection: the
//! back-out to 0 N·m and an idle with the torque oscillating around zero, 10 s each, on both
//! solvers. Before the held regime existed both froze (the damper switched between its drive
//! and coast sides at every crossing, the crossings shrinking the steps towards zero).

use driveline::model::Model;
use driveline::transient::{Simulator, SolverKind, SolverOptions};
use std::path::PathBuf;

fn car() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/compact_fwd_car.toml");
    Model::from_path(&path).unwrap()
}

/// What a run records at every internal step.
struct Run {
    time: Vec<f64>,
    flywheel_speed: Vec<f64>,
    flywheel_angle: Vec<f64>,
    vehicle_velocity: Vec<f64>,
    /// Switches counted at every step.
    switches: Vec<u64>,
    /// Steps at whose end the clutch is in another state than at their start.
    clutch_changes: Vec<u64>,
    /// Energy residual at the end, relative to the largest energy that flowed.
    energy_residual: f64,
    /// The run's equivalent mass at the vehicle, `x^T M x / v^2` of the initial (rigid-body)
    /// speeds, kg, and each drag's relative speed per vehicle velocity.
    equivalent_mass: f64,
    drag_ratios: Vec<(String, f64)>,
    /// Final configuration.
    configuration: String,
}

fn run(kind: SolverKind, rpm: f64, torque: impl Fn(f64) -> f64, duration: f64) -> Run {
    let model = car();
    let options = SolverOptions {
        solver: kind,
        ..SolverOptions::default()
    };
    let h = options.step;
    let mut sim = Simulator::new(&model, options).unwrap();
    sim.track_energy(true);
    sim.initialize(rpm, torque(0.0)).unwrap();
    let asm = sim.assembly();
    let (fly, veh) = (asm.node("flywheel").unwrap(), asm.node("vehicle").unwrap());
    // Rigid-body speeds at t = 0 (every node at the speed of the input's rotation).
    let v0 = sim.speed(veh);
    let ratios: Vec<f64> = asm.nodes().map(|i| sim.speed(i) / v0).collect();
    let equivalent_mass: f64 = asm
        .mass_full
        .iter()
        .map(|&(i, j, m)| m * ratios[i] * ratios[j])
        .sum();
    let drag_ratios = model
        .elements
        .iter()
        .filter_map(|e| match e {
            driveline::model::Element::Drag(d) => {
                let r = |n: &str| ratios[asm.node(n).unwrap().index()];
                let rel = match d.nodes.as_slice() {
                    [a, b] => r(a) - r(b),
                    [a] => r(a),
                    _ => unreachable!(),
                };
                Some((d.name.clone(), rel))
            }
            _ => None,
        })
        .collect();
    let initial = sim.energy();
    let steps = (duration / h).round() as usize;
    let mut out = Run {
        time: vec![0.0],
        flywheel_speed: vec![sim.speed(fly)],
        flywheel_angle: vec![sim.angle(fly)],
        vehicle_velocity: vec![sim.speed(veh)],
        switches: vec![0],
        clutch_changes: vec![0],
        energy_residual: 0.0,
        equivalent_mass,
        drag_ratios,
        configuration: String::new(),
    };
    let mut largest = 0.0f64;
    let clutch = sim
        .assembly()
        .couplings
        .iter()
        .position(|c| sim.assembly().element_names[c.element] == "clutch")
        .unwrap();
    for _ in 0..steps {
        let t = sim.time();
        let before = sim.configuration().states[clutch];
        sim.step(torque(t + h)).unwrap();
        let changed = sim.configuration().states[clutch] != before;
        out.clutch_changes
            .push(out.clutch_changes.last().unwrap() + u64::from(changed));
        out.time.push(sim.time());
        out.flywheel_speed.push(sim.speed(fly));
        out.flywheel_angle.push(sim.angle(fly));
        out.vehicle_velocity.push(sim.speed(veh));
        out.switches.push(sim.switches());
        let e = sim.energy();
        largest = largest.max(e.engine_work.abs()).max(initial.kinetic);
    }
    out.energy_residual = sim.energy().residual(&initial) / largest;
    out.configuration = sim.configuration().describe(sim.assembly());
    out
}

/// 80 N·m until 1 s, then 0 N·m (a 0.1 ms ramp).
fn back_out(t: f64) -> f64 {
    80.0 * (1.0 - ((t - 1.0) / 1e-4).clamp(0.0, 1.0))
}

/// Idle: +-2 N·m at 20 Hz around zero (inside the preload band, -3 to 4 N·m).
fn idle(t: f64) -> f64 {
    2.0 * (2.0 * std::f64::consts::PI * 20.0 * t).sin()
}

fn at(r: &Run, t: f64) -> usize {
    r.time.partition_point(|&x| x < t - 1e-9)
}

/// The crank angle advances as the integral of the crank speed (the trapezoidal rule is the
/// Newmark scheme's own, exact to rounding within a configuration): a frozen solution, whose
/// angle stands while its speed reads hundreds of rad/s, fails by whole radians.
fn assert_angle_is_the_integral_of_the_speed(r: &Run, label: &str) {
    let mut integral = 0.0;
    let mut worst = 0.0f64;
    for k in 1..r.time.len() {
        let h = r.time[k] - r.time[k - 1];
        integral += 0.5 * h * (r.flywheel_speed[k] + r.flywheel_speed[k - 1]);
        let advanced = r.flywheel_angle[k] - r.flywheel_angle[0];
        worst = worst.max((advanced - integral).abs());
    }
    eprintln!(
        "{label}: angle {integral:.3} rad, largest difference from the integral {worst:.3e} rad"
    );
    // Switches carry the state to a new basis (a projection that moves the angle by the
    // elastic part the new basis cannot represent, micro-radians at most).
    assert!(
        worst < 1e-6 * integral,
        "{label}: {worst} rad over {integral} rad"
    );
}

/// The coasting vehicle as a one-degree-of-freedom model, integrated independently (RK4 on a
/// step 10x finer): `m_eq dv/dt = -F_road(v) - sum_drags T(r v) r`, with the equivalent mass and
/// each drag's speed ratio of the driveline moving as a rigid body (the clutch held, every
/// mesh in contact).
fn coast_down(model: &Model, r: &Run, from: f64, to: f64) -> f64 {
    let road = model
        .loads
        .iter()
        .map(|l| match l {
            driveline::model::Load::RoadLoad(l) => l.clone(),
        })
        .next()
        .unwrap();
    let drags: Vec<(f64, f64, f64, f64)> = model
        .elements
        .iter()
        .filter_map(|e| match e {
            driveline::model::Element::Drag(d) => {
                let ratio = r.drag_ratios.iter().find(|(n, _)| *n == d.name).unwrap().1;
                Some((d.viscous, d.constant, d.smoothing.unwrap_or(100.0), ratio))
            }
            _ => None,
        })
        .collect();
    let force = |v: f64| {
        let rolling = road.rolling
            * std::f64::consts::FRAC_2_PI
            * (road.smoothing.unwrap_or(10.0) * v).atan();
        let mut f = rolling + road.aero * v * v.abs();
        for &(viscous, constant, smoothing, ratio) in &drags {
            let w = ratio * v;
            let t = viscous * w + constant * std::f64::consts::FRAC_2_PI * (smoothing * w).atan();
            f += t * ratio;
        }
        -f / r.equivalent_mass
    };
    let h = 1e-5;
    let mut v = r.vehicle_velocity[at(r, from)];
    let n = ((to - from) / h).round() as usize;
    for _ in 0..n {
        let k1 = force(v);
        let k2 = force(v + 0.5 * h * k1);
        let k3 = force(v + 0.5 * h * k2);
        let k4 = force(v + h * k3);
        v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    v
}

/// The run ends with the clutch held, its crank angle the integral of its speed, its energy
/// balanced (the engine's work and the initial kinetic energy against what is stored and
/// dissipated; the switches' projections lose a little, the held clutch's impact is booked as
/// hysteresis), and the vehicle's speed from `from` to 10 s that of [`coast_down`] within
/// `tolerance` of a drop of at least `least_drop` m/s.
fn assert_coasts_held(
    model: &Model,
    r: &Run,
    label: &str,
    from: f64,
    least_drop: f64,
    tolerance: f64,
) {
    assert!(
        r.configuration.contains("clutch=held"),
        "{label}: {}",
        r.configuration
    );
    assert_angle_is_the_integral_of_the_speed(r, label);
    assert!(
        r.energy_residual.abs() < 1e-5,
        "{label}: {}",
        r.energy_residual
    );
    let start = r.vehicle_velocity[at(r, from)];
    let predicted = coast_down(model, r, from, 10.0);
    let simulated = r.vehicle_velocity[at(r, 10.0)];
    let drop = start - predicted;
    eprintln!(
        "{label}: vehicle {start:.6} m/s at {from} s, {simulated:.6} at 10 s, coasting model \
         {predicted:.6}"
    );
    assert!(
        drop > least_drop,
        "{label}: the vehicle slows down by {drop} m/s"
    );
    assert!(
        (simulated - predicted).abs() < tolerance * drop,
        "{label}: {simulated} vs {predicted} m/s"
    );
}

/// Switches in `(from, to]`, of every coupling and of the clutch.
fn switches_between(r: &Run, from: f64, to: f64) -> (u64, u64) {
    let (i, j) = (at(r, from), at(r, to));
    (
        r.switches[j] - r.switches[i],
        r.clutch_changes[j] - r.clutch_changes[i],
    )
}

#[test]
fn the_back_out_to_zero_torque_coasts_with_the_clutch_held() {
    let model = car();
    let runs: Vec<Run> = [SolverKind::PseudoModal, SolverKind::Full]
        .into_iter()
        .map(|kind| run(kind, 2000.0, back_out, 10.0))
        .collect();
    for (r, label) in runs.iter().zip(["pseudo-modal", "full"]) {
        let (after, clutch) = switches_between(r, 1.0, 10.0);
        let (late, _) = switches_between(r, 5.0, 10.0);
        eprintln!(
            "{label}: {after} switches after the drop, the clutch's {clutch}, {late} after 5 s; \
             energy residual {:.2e}, end configuration {}",
            r.energy_residual, r.configuration
        );
        // The surge after the drop (about 4.4 Hz, decaying over some 1.5 s) swings the
        // clutch's torque out of its band and back ten times or so: a few changes per passage
        // (held, idle stage, main stage and back); the loose gears and the engaged meshes
        // rattle meanwhile, then the driveline coasts with the clutch held and every gear
        // resting on a flank. Frozen, the clutch alone switched some 150 000 times.
        assert!(clutch < 100, "{label}: the clutch changed {clutch} times");
        // (Some 5 000: 1 300 a second while the surge lasts, as in the rattling FMU
        // benchmark; every step advances.)
        assert!(after < 10_000, "{label}: {after} switches after the drop");
        assert!(late < 10, "{label}: {late} switches after 5 s");
        // The coast from 4 s, the surge decayed: within 1e-3 of the speed lost (measured
        // 3e-4).
        assert_coasts_held(&model, r, label, 4.0, 0.5, 1e-3);
    }
    // Pseudo-modal (20 modes) against the full solver over the coast.
    let (a, b) = (&runs[0], &runs[1]);
    for t in [2.0, 4.0, 7.0, 10.0] {
        let (i, j) = (at(a, t), at(b, t));
        let (va, vb) = (a.vehicle_velocity[i], b.vehicle_velocity[j]);
        let (wa, wb) = (a.flywheel_speed[i], b.flywheel_speed[j]);
        eprintln!("t = {t}: vehicle {va:.6} / {vb:.6} m/s, flywheel {wa:.4} / {wb:.4} rad/s");
        assert!((va - vb).abs() < 1e-3 * vb, "t = {t}: {va} vs {vb}");
        assert!((wa - wb).abs() < 1e-3 * wb, "t = {t}: {wa} vs {wb}");
    }
}

#[test]
fn an_idle_around_zero_torque_holds_the_clutch() {
    let model = car();
    let runs: Vec<Run> = [SolverKind::PseudoModal, SolverKind::Full]
        .into_iter()
        .map(|kind| run(kind, 800.0, idle, 10.0))
        .collect();
    for (r, label) in runs.iter().zip(["pseudo-modal", "full"]) {
        let (total, clutch) = switches_between(r, 0.0, 10.0);
        let (late, _) = switches_between(r, 1.0, 10.0);
        eprintln!(
            "{label}: {total} switches, the clutch's {clutch}, {late} after 1 s; energy \
             residual {:.2e}, end configuration {}",
            r.energy_residual, r.configuration
        );
        // 200 periods of the torque inside the band: the clutch stays held from the start; the
        // gears move once from their drive flanks to the coast flanks that the coasting
        // vehicle loads (a few bounces each), then rest there.
        assert_eq!(clutch, 0, "{label}: the clutch changed {clutch} times");
        assert!(total < 100, "{label}: {total} switches");
        assert!(late < 5, "{label}: {late} switches after 1 s");
        // The torque's mean is zero: the vehicle coasts as the one-degree-of-freedom model
        // (the torque's work over whole periods is the oscillation's, not a drive).
        assert_coasts_held(&model, r, label, 1.0, 0.3, 1e-2);
    }
    let (a, b) = (&runs[0], &runs[1]);
    let (i, j) = (at(a, 10.0), at(b, 10.0));
    assert!(
        (a.flywheel_speed[i] - b.flywheel_speed[j]).abs() < 1e-3 * b.flywheel_speed[j],
        "{} vs {}",
        a.flywheel_speed[i],
        b.flywheel_speed[j]
    );
}
