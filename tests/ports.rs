//! Ports: the compact car cut at its hubs, driven by the tyre torques the whole car's run
//! recorded, moves as the whole car does; bad port names are refused.

mod common;

use common::{example, model_error};
use driveline::model::Model;
use driveline::transient::{
    PortLaw, Scenario, Simulator, SolverKind, SolverOptions, TorqueInput, TransientError,
};

/// The engine torque both runs take (held over each step), N·m: 30 N·m, then down to -30 N·m
/// from 20 ms to 70 ms (a tip-out: the drive shafts unwind and the clutch damper passes from
/// its drive side to its coast side; the main meshes reach their backlash at about 85 ms).
fn tip_out(t: f64) -> f64 {
    30.0 - 60.0 * ((t - 0.02) / 0.05).clamp(0.0, 1.0)
}

const RPM: f64 = 2000.0;

/// Tyre torques recorded at every internal step, linear in between (the table of the issue).
struct Recorded {
    step: f64,
    /// Per step `k` (time `k step`), the load of each port.
    loads: Vec<[f64; 2]>,
}

impl PortLaw for Recorded {
    fn loads(&self, t: f64, out: &mut [f64]) {
        let x = (t / self.step).clamp(0.0, (self.loads.len() - 1) as f64);
        let k = (x.floor() as usize).min(self.loads.len() - 2);
        let s = x - k as f64;
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.loads[k][j] + s * (self.loads[k + 1][j] - self.loads[k][j]);
        }
    }
}

/// The channels compared, at every step: flywheel, left and right wheel speeds (rad/s), the
/// clutch and both drive-shaft torques (N·m).
const CHANNELS: [&str; 6] = [
    "flywheel speed",
    "wheel_left speed",
    "wheel_right speed",
    "clutch torque",
    "driveshaft_left torque",
    "driveshaft_right torque",
];

fn channels(sim: &Simulator) -> [f64; 6] {
    let asm = sim.assembly();
    let node = |n: &str| sim.speed(asm.node(n).unwrap());
    let element = |e: &str| sim.element_output(asm.element(e).unwrap());
    [
        node("flywheel"),
        node("wheel_left"),
        node("wheel_right"),
        element("clutch"),
        element("driveshaft_left"),
        element("driveshaft_right"),
    ]
}

/// The whole car's run of `steps` from the initial torque `tip_out(0) (1 + perturbation)`:
/// its channels, the tyres' torques on the wheels (`-R F`) and its switch count.
fn whole_car(
    options: &SolverOptions,
    steps: usize,
    perturbation: f64,
) -> (Vec<[f64; 6]>, Recorded, u64) {
    let model = Model::from_path(&example("compact_fwd_car.toml")).unwrap();
    let mut sim = Simulator::new(&model, options.clone()).unwrap();
    sim.initialize(RPM, tip_out(0.0) * (1.0 + perturbation))
        .unwrap();
    let asm = sim.assembly().clone();
    let tyres = [
        asm.element("tyre_left").unwrap(),
        asm.element("tyre_right").unwrap(),
    ];
    let radius = 0.287;
    let torques = |sim: &Simulator| tyres.map(|t| -radius * sim.element_output(t));
    let mut out = vec![channels(&sim)];
    let mut loads = vec![torques(&sim)];
    for k in 0..steps {
        sim.step(tip_out(k as f64 * options.step)).unwrap();
        out.push(channels(&sim));
        loads.push(torques(&sim));
    }
    let recorded = Recorded {
        step: options.step,
        loads,
    };
    (out, recorded, sim.switches())
}

/// The car at its hubs under the recorded tyre torques.
fn at_hubs(options: &SolverOptions, recorded: &Recorded) -> Vec<[f64; 6]> {
    let model = Model::from_path(&example("compact_fwd_car_at_hubs.toml")).unwrap();
    let mut sim = Simulator::new(&model, options.clone()).unwrap();
    sim.set_port_loads(&recorded.loads[0]).unwrap();
    sim.initialize(RPM, tip_out(0.0)).unwrap();
    let mut out = vec![channels(&sim)];
    for k in 0..recorded.loads.len() - 1 {
        let torque = TorqueInput::Held(tip_out(k as f64 * options.step));
        sim.step_loaded(torque, recorded, options.step).unwrap();
        out.push(channels(&sim));
    }
    out
}

/// Per channel, the largest difference of two runs and the largest magnitude of the first.
fn differences(a: &[[f64; 6]], b: &[[f64; 6]]) -> [(f64, f64); 6] {
    std::array::from_fn(|c| {
        let worst = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x[c] - y[c]).abs())
            .fold(0.0, f64::max);
        let range = a.iter().map(|x| x[c].abs()).fold(0.0, f64::max);
        (worst, range)
    })
}

fn options(solver: SolverKind) -> SolverOptions {
    let options = SolverOptions {
        solver,
        modal_damping: 0.0,
        ..SolverOptions::default()
    };
    match solver {
        SolverKind::PseudoModal => options.retaining(Some(usize::MAX), None),
        SolverKind::Full => options,
    }
}

/// Both runs solve the same equations at every step's end: the average-acceleration step is
/// invariant under a change of coordinates (every mode kept, no modal damping: element dampers
/// only, which both models share), and the tyre torque the whole car has at a step's end is
/// the table's value there, so the table's interpolation error is zero wherever the scheme
/// takes the load (no switch splits a step before the main meshes reach their backlash, at
/// about 85 ms; the test checks there is none). What remains is rounding: the speeds within
/// 1e-10 of their range (some 1e-9 of the time's products' accumulated rounding, with the
/// initial speeds' port weight leaving 1e-9 of the driveline's inertia asymmetry), the
/// torques within 1e-9 of their range plus the clutch's friction slope (`sigma H`, 1200
/// N·m·s/rad) times twice the speeds' bound (the friction torque follows the clutch's
/// deflection rate, a difference of two speeds).
fn compare(solver: SolverKind) {
    let options = options(solver);
    let (whole, recorded, switches) = whole_car(&options, 800, 0.0);
    assert_eq!(switches, 0, "the window is one of no switch");
    let hubs = at_hubs(&options, &recorded);
    let friction_slope = 100.0 * 12.0;
    let speed_bound = |range: f64| 1e-10 * range;
    let fly_range = whole.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
    for (c, (worst, range)) in differences(&whole, &hubs).into_iter().enumerate() {
        let bound = if c < 3 {
            speed_bound(range)
        } else {
            1e-9 * range + friction_slope * 2.0 * speed_bound(fly_range)
        };
        println!(
            "{solver:?} {}: largest difference {worst:.3e} (range {range:.3e}, bound {bound:.3e})",
            CHANNELS[c]
        );
        assert!(
            worst <= bound,
            "{}: the car at its hubs departs from the whole car by {worst:e} (bound {bound:e})",
            CHANNELS[c]
        );
    }
    // The run is a real tip-out: the wheels slow and the drive shafts unwind.
    let (first, last) = (&whole[0], &whole[whole.len() - 1]);
    assert!(last[1] < first[1] - 0.1, "the wheels must slow down");
    assert!(last[4] < 0.2 * first[4], "the drive shafts must unwind");
}

#[test]
fn the_car_at_its_hubs_follows_the_whole_car_under_its_tyre_torques_full_solver() {
    compare(SolverKind::Full);
}

#[test]
fn the_car_at_its_hubs_follows_the_whole_car_under_its_tyre_torques_pseudo_modal() {
    compare(SolverKind::PseudoModal);
}

/// Past the backlash the loose gears rattle, and the run's impacts amplify any difference:
/// the whole car started at a torque 1e-13 relative higher departs from itself by some 1e-3
/// rad/s within 0.15 s. The car at its hubs under the whole car's tyre torques (every switch
/// now splits a step, where the table is interpolated) stays within three times that
/// sensitivity (the two differences are of one kind: a perturbation of the size of rounding,
/// amplified by the impacts; a load taken at the wrong time or of the wrong size departs by
/// the size of the load's change over a step, orders above).
#[test]
fn through_the_backlash_and_the_rattle_the_car_at_its_hubs_stays_within_the_runs_sensitivity() {
    for solver in [SolverKind::Full, SolverKind::PseudoModal] {
        let options = options(solver);
        let (whole, recorded, switches) = whole_car(&options, 3000, 0.0);
        let (perturbed, _, _) = whole_car(&options, 3000, 1e-13);
        assert!(switches > 100, "the meshes must switch ({switches})");
        let hubs = at_hubs(&options, &recorded);
        let own = differences(&whole, &perturbed);
        for (c, (worst, range)) in differences(&whole, &hubs).into_iter().enumerate() {
            let sensitivity = own[c].0;
            println!(
                "{solver:?} {}: largest difference {worst:.3e}, the perturbed run's {sensitivity:.3e} \
                 (range {range:.3e}, {switches} switches)",
                CHANNELS[c]
            );
            assert!(
                worst <= 3.0 * sensitivity,
                "{}: {worst:e} (the perturbed run's {sensitivity:e}, range {range:e})",
                CHANNELS[c]
            );
        }
    }
}

#[test]
fn port_names_are_checked() {
    let at_hubs = std::fs::read_to_string(example("compact_fwd_car_at_hubs.toml")).unwrap();
    for (ports, message) in [
        (
            r#"["wheel_left", "wheel_rigth"]"#,
            "unknown node 'wheel_rigth'",
        ),
        (
            r#"["wheel_left", "wheel_left"]"#,
            "'wheel_left' is a port twice",
        ),
    ] {
        let bad = at_hubs.replace(
            r#"ports = ["wheel_left", "wheel_right"]"#,
            &format!("ports = {ports}"),
        );
        let e = model_error(&bad);
        assert!(e.contains("ports[2]") && e.contains(message), "{e}");
    }
}

#[test]
fn port_loads_are_checked() {
    let model = Model::from_path(&example("compact_fwd_car_at_hubs.toml")).unwrap();
    let mut sim = Simulator::new(&model, SolverOptions::default()).unwrap();
    let e = sim.set_port_loads(&[1.0]).unwrap_err();
    assert!(
        matches!(e, TransientError::PortCount { given: 1, ports: 2 }),
        "{e}"
    );
    let e = sim
        .set_port_loads(&[1.0, f64::NAN])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("port 'wheel_right'") && e.contains("not finite"),
        "{e}"
    );
}

#[test]
fn a_scenario_loads_only_the_models_ports() {
    let dir = example("compact_fwd_car_at_hubs.toml");
    let dir = dir.parent().unwrap();
    let text = |port: &str| {
        format!(
            "format = \"driveline-scenario/1\"\nmodel = \"compact_fwd_car_at_hubs.toml\"\n\
             duration = 0.01\nstep = 1e-4\n[excitation]\nmean_torque = 30.0\n\
             [[port]]\nnode = \"{port}\"\nload = [[0.0, -100.0], [0.01, -120.0]]\n"
        )
    };
    let model = Model::from_path(&example("compact_fwd_car_at_hubs.toml")).unwrap();
    let bad = Scenario::from_toml_str(&text("crown"), "s.toml", Some(dir)).unwrap();
    let e = bad.apply_to(&model).unwrap_err().to_string();
    assert!(
        e.contains("port[1].node")
            && e.contains("'crown' is not a port")
            && e.contains("wheel_left, wheel_right"),
        "{e}"
    );
    let good = Scenario::from_toml_str(&text("wheel_left"), "s.toml", Some(dir)).unwrap();
    let schedules = good.port_schedules(&model);
    let mut loads = [0.0; 2];
    schedules.loads(0.005, &mut loads);
    assert_eq!(loads, [-110.0, 0.0]);
}

/// The at-hubs FMU's port inputs drive its simulator as the simulator's own port API does:
/// held inputs as loads set at each communication point, FMI 2 input derivatives as the
/// loads' expansion taken at every internal step's end. Bit for bit, as both are one
/// computation.
#[test]
fn the_fmus_port_inputs_are_the_simulators_port_loads() {
    use driveline::fmi::slave::Slave;
    use driveline::fmi::unit::Unit;
    use driveline::fmi::variables::VarType;
    let model = Model::from_path(&example("compact_fwd_car_at_hubs.toml")).unwrap();
    let mut slave = Slave::new(model.clone());
    let vr = |name: &str| slave.table().by_name(name).expect(name).value_reference;
    let (left, right, torque) = (
        vr("wheel_left.load_torque"),
        vr("wheel_right.load_torque"),
        vr("engine_torque"),
    );
    let speeds = [vr("wheel_left.speed"), vr("wheel_right.speed")];
    let angle = vr("wheel_left.angle");
    slave
        .set(
            &[torque, left, right],
            &[40.0, -250.0, -255.0],
            VarType::Real,
        )
        .unwrap();
    slave.exit_initialization().unwrap();
    let mut sim = Simulator::new(&model, SolverOptions::default()).unwrap();
    sim.set_port_loads(&[-250.0, -255.0]).unwrap();
    sim.initialize(1000.0, 40.0).unwrap();
    let (wl, wr) = (
        sim.assembly().node("wheel_left").unwrap(),
        sim.assembly().node("wheel_right").unwrap(),
    );
    let h = 1e-3;
    /// The loads as a law: a value and a slope from the communication point `from`.
    struct Linear {
        from: f64,
        values: [f64; 2],
        slopes: [f64; 2],
    }
    impl PortLaw for Linear {
        fn loads(&self, t: f64, out: &mut [f64]) {
            for ((o, v), s) in out.iter_mut().zip(self.values).zip(self.slopes) {
                *o = v + (t - self.from) * s;
            }
        }
    }
    for k in 0..50 {
        let t = k as f64 * h;
        let values = [-250.0 - 200.0 * t, -255.0 - 190.0 * t];
        let slopes = if k % 2 == 0 {
            [0.0, 0.0]
        } else {
            [-200.0, -190.0]
        };
        slave.set(&[left, right], &values, VarType::Real).unwrap();
        if k % 2 == 1 {
            slave
                .set_input_derivatives(&[left, right], &[1, 1], &slopes)
                .unwrap();
        }
        slave.do_step(t, h).unwrap();
        sim.set_port_loads(&values).unwrap();
        let law = Linear {
            from: sim.time(),
            values,
            slopes,
        };
        for _ in 0..10 {
            sim.step_loaded(TorqueInput::Held(40.0), &law, 1e-4)
                .unwrap();
        }
        let mut out = [0.0; 3];
        slave
            .get(&[speeds[0], speeds[1], angle], &mut out, VarType::Real)
            .unwrap();
        assert_eq!(
            out.map(f64::to_bits),
            [sim.speed(wl), sim.speed(wr), sim.angle(wl)].map(f64::to_bits),
            "communication step {k}"
        );
    }
    // The wheels took the loads: under 40 N·m through 7.93 (317 N·m) against 505 N·m and
    // more at the hubs, the driveline slows.
    assert!(sim.speed(wl) < 1000.0 * std::f64::consts::PI / 30.0 / 7.9);
}

/// The ports' work enters the energy balance: at the hubs under varying wheel torques the
/// engine's and the ports' work equal the change of kinetic and strain energy plus what the
/// dampers, the clutch's friction and the drags took, to the scheme's bound (the trapezoidal
/// rule of the loads' work over each step is the scheme's own: the residual is rounding and
/// the smooth forces' iteration, 1e-6 of the work as for the whole car's runs).
#[test]
fn the_ports_work_closes_the_energy_balance() {
    let model = Model::from_path(&example("compact_fwd_car_at_hubs.toml")).unwrap();
    for solver in [SolverKind::Full, SolverKind::PseudoModal] {
        let mut sim = Simulator::new(
            &model,
            SolverOptions {
                solver,
                ..SolverOptions::default()
            },
        )
        .unwrap();
        struct Swing;
        impl PortLaw for Swing {
            fn loads(&self, t: f64, out: &mut [f64]) {
                let swing = 150.0 * (2.0 * std::f64::consts::PI * 8.0 * t).sin();
                out[0] = -200.0 + swing;
                out[1] = -210.0 - 0.5 * swing;
            }
        }
        sim.set_port_loads(&[-200.0, -210.0]).unwrap();
        sim.initialize(2000.0, 50.0).unwrap();
        sim.track_energy(true);
        let initial = sim.energy();
        for _ in 0..3000 {
            sim.step_loaded(TorqueInput::Held(50.0), &Swing, 1e-4)
                .unwrap();
        }
        let e = sim.energy();
        let residual = e.residual(&initial);
        println!(
            "{solver:?}: engine work {:.3} J, port work {:.3} J, residual {residual:.3e} J",
            e.engine_work, e.port_work
        );
        assert!(e.port_work < -0.5 * e.engine_work.abs(), "{e:?}");
        assert!(
            residual.abs() < 1e-6 * (e.engine_work.abs() + e.port_work.abs()),
            "{solver:?}: residual {residual:e} of {e:?}"
        );
    }
}

/// A scenario drives the ports from its tables (inline and from a CSV file): the run's CSV
/// ends with a load column per port, each row the table's value at its time, and the wheel
/// the tyre holds back turns slower than the free one.
#[test]
fn a_scenario_runs_with_its_port_tables() {
    let dir = std::env::temp_dir().join(format!("driveline-ports-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("right.csv"), "time,load\n0,-20\n0.05,-60\n").unwrap();
    let model_path = example("compact_fwd_car_at_hubs.toml");
    let text = format!(
        "format = \"driveline-scenario/1\"\nmodel = \"{}\"\nduration = 0.1\nstep = 1e-4\n\
         output_interval = 1e-3\ninitial_rpm = 2000.0\n[excitation]\nmean_torque = 30.0\n\
         [[port]]\nnode = \"wheel_left\"\nload = [[0.0, -20.0], [0.05, -300.0]]\n\
         [[port]]\nnode = \"wheel_right\"\nload_file = \"right.csv\"\n",
        model_path.display()
    );
    let scenario = Scenario::from_toml_str(&text, "s.toml", Some(&dir)).unwrap();
    let model = scenario
        .apply_to(&Model::from_path(&model_path).unwrap())
        .unwrap();
    let out = driveline::transient::run(&model, &scenario, scenario.solver_options(), &mut |_| {})
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let rec = &out.recording;
    let n = rec.columns.len();
    assert_eq!(
        rec.columns[n - 2..],
        ["wheel_left.load_torque", "wheel_right.load_torque"]
    );
    let table = |t: f64, a: f64, b: f64| a + (b - a) * (t / 0.05).min(1.0);
    for row in &rec.rows {
        let t = row[0];
        assert!(
            (row[n - 2] - table(t, -20.0, -300.0)).abs() < 1e-9,
            "{row:?}"
        );
        assert!(
            (row[n - 1] - table(t, -20.0, -60.0)).abs() < 1e-9,
            "{row:?}"
        );
    }
    let left = rec.column("wheel_left.speed").unwrap();
    let right = rec.column("wheel_right.speed").unwrap();
    let last = left.len() - 1;
    assert!(
        left[last] < right[last] - 0.5,
        "the differential lets the held-back wheel slow: {} vs {}",
        left[last],
        right[last]
    );
}
