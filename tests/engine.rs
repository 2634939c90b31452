//! The engine model against the thermodynamics and kinematics it is built on: the adiabat,
//! pumping work, the reciprocating masses' order series, the first law recovered from the
//! computed pressure, the indicated work as a loop integral, and the file's errors.

use driveline::engine::{Engine, EngineSpec, OperatingPoint};
use driveline::io::EngineFile;
use std::f64::consts::PI;

fn example() -> EngineSpec {
    EngineFile::default_engine()
}

/// Piston travel, written here from the slider-crank (not the library's).
fn volume(spec: &EngineSpec, phi: f64) -> f64 {
    let g = &spec.geometry;
    let (r, l) = (0.5 * g.stroke, g.conrod);
    let area = PI * g.bore * g.bore / 4.0;
    let s = r * (1.0 - phi.cos()) + l - (l * l - (r * phi.sin()).powi(2)).sqrt();
    area * g.stroke / (g.compression_ratio - 1.0) + area * s
}

/// Composite Simpson over one period of `f` sampled at `n` (a multiple of 8) uniform points:
/// exact to O(h⁴) on each smooth piece when the kinks (every 180° of a cylinder's cycle) fall
/// on even nodes.
fn periodic_simpson(samples: &[f64], period: f64) -> f64 {
    let n = samples.len();
    assert_eq!(n % 8, 0);
    let h = period / n as f64;
    let weighted: f64 = samples
        .iter()
        .enumerate()
        .map(|(k, x)| if k % 2 == 0 { 2.0 * x } else { 4.0 * x })
        .sum();
    h / 3.0 * weighted
}

/// `n` uniform crank angles over 720°.
fn angles(n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| 4.0 * PI * k as f64 / n as f64)
}

fn motored_at(spec: EngineSpec, intake: f64, exhaust: f64) -> (Engine, OperatingPoint) {
    let mut spec = spec;
    spec.gas.intake_pressure_idle = intake;
    spec.gas.intake_pressure_full = intake;
    spec.gas.exhaust_pressure = exhaust;
    let engine = Engine::new(spec);
    let point = engine.operating_point(0.5, false);
    (engine, point)
}

#[test]
fn a_motored_cylinder_follows_the_adiabat_and_does_no_net_work() {
    let (engine, point) = motored_at(example(), 1.0e5, 1.0e5);
    let spec = engine.spec().clone();
    let gamma = spec.gas.gamma;
    let start = 1.0e5 * volume(&spec, -PI).powf(gamma);
    let mut worst: f64 = 0.0;
    for k in 0..=3600 {
        // Off the pressure grid too: 0.1° steps shifted by a third of one.
        let phi = -PI + (k as f64 + 1.0 / 3.0) * 2.0 * PI / 3601.0;
        let (p, _) = engine.cylinder_pressure(&point, 0, phi);
        worst = worst.max((p * volume(&spec, phi).powf(gamma) / start - 1.0).abs());
    }
    println!("p V^gamma: largest relative deviation {worst:.2e}");
    // Interpolation of the pressure grid (Hermite, O(h^4 p''''/384) of its 0.1°): below 1e-9.
    assert!(worst < 1e-9, "{worst:e}");
    let gas: Vec<f64> = angles(14400)
        .map(|a| engine.torque(&point, a, 200.0).gas)
        .collect();
    let mean = periodic_simpson(&gas, 4.0 * PI) / (4.0 * PI);
    let scale = gas.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    println!("motored, equal pressures: mean gas torque {mean:.3e} N·m of peaks {scale:.1} N·m");
    assert!(mean.abs() < 1e-8 * scale, "{mean:e} of {scale}");
}

#[test]
fn the_motored_mean_torque_is_the_pumping_work() {
    let (intake, exhaust) = (0.35e5, 1.05e5);
    let (engine, point) = motored_at(example(), intake, exhaust);
    let g = &engine.spec().geometry;
    let cylinder = PI * g.bore * g.bore / 4.0 * g.stroke;
    let expected = g.cylinders as f64 * (intake - exhaust) * cylinder / (4.0 * PI);
    let gas: Vec<f64> = angles(14400)
        .map(|a| engine.torque(&point, a, 200.0).gas)
        .collect();
    let mean = periodic_simpson(&gas, 4.0 * PI) / (4.0 * PI);
    println!("pumping: mean gas torque {mean:.9} N·m, n (p_in - p_ex) V_d / 4pi {expected:.9}");
    assert!(
        (mean - expected).abs() < 1e-8 * expected.abs(),
        "{mean} vs {expected}"
    );
}

#[test]
fn the_inertia_torque_of_an_inline_four_holds_the_even_orders_of_its_series() {
    let engine = Engine::new(example());
    let point = engine.operating_point(0.5, true);
    let omega = 300.0;
    let samples: Vec<f64> = angles(1440)
        .map(|a| engine.torque(&point, a, omega).inertia)
        .collect();
    let g = &engine.spec().geometry;
    let (r, lambda) = (0.5 * g.stroke, 0.5 * g.stroke / g.conrod);
    let scale = 4.0 * g.reciprocating_mass * r * r * omega * omega;
    let mean = samples.iter().sum::<f64>() / samples.len() as f64;
    assert!(mean.abs() < 1e-12 * scale, "cycle mean {mean:e}");
    let orders = driveline::engine::orders(&samples, 12.0);
    for o in &orders {
        let even = (o.order / 2.0).fract() == 0.0;
        if !even {
            assert!(
                o.amplitude < 1e-12 * scale,
                "order {}: {:e}",
                o.order,
                o.amplitude
            );
        }
    }
    // s'² = r² (sin² + lambda sin sin2 (1 - u)^-1/2 + lambda²/4 sin² 2 (1 - u)^-1), u = lambda² sin²:
    // its cos 2 theta coefficient is -(1/2 + lambda⁴/32 + lambda⁶/32 + 7 lambda⁸/256 + ...), and
    // T = -m omega² (s'²)'/2 per cylinder, the four in phase at order 2.
    let series = scale * (0.5 + lambda.powi(4) / 32.0 + lambda.powi(6) / 32.0);
    let next = scale * 7.0 * lambda.powi(8) / 256.0;
    let second = orders.iter().find(|o| o.order == 2.0).unwrap();
    println!(
        "order 2: {:.9} N·m, series to lambda^6 {series:.9}, next term {next:.2e}",
        second.amplitude
    );
    assert!((second.amplitude - series).abs() < 2.0 * next);
    assert!(
        (second.amplitude - series).abs() > 0.5 * next,
        "the lambda^8 term is there"
    );
    // The sign: -1/2 m r² omega² sin 2 theta per cylinder, a phase of pi.
    assert!((second.phase - PI).abs() < 1e-9, "phase {}", second.phase);
    assert!(orders.iter().find(|o| o.order == 4.0).unwrap().amplitude > 1e-3 * scale);
}

#[test]
fn the_first_law_recovers_the_wiebe_heat_release_from_the_pressure() {
    let spec = example();
    let engine = Engine::new(spec.clone());
    let point = engine.operating_point(1.0, true);
    let gamma = spec.gas.gamma;
    let c = &spec.combustion;
    let wiebe = |phi: f64| {
        let y = (phi.to_degrees() - c.start_deg) / c.duration_deg;
        if y <= 0.0 {
            0.0
        } else {
            1.0 - (-c.wiebe_a * y.powf(c.wiebe_m + 1.0)).exp()
        }
    };
    let n = 36000;
    let h = 2.0 * PI / n as f64;
    let phi = |k: usize| -PI + k as f64 * h;
    let p: Vec<f64> = (0..=n)
        .map(|k| engine.cylinder_pressure(&point, 0, phi(k)).0)
        .collect();
    let v: Vec<f64> = (0..=n).map(|k| volume(&spec, phi(k))).collect();
    // dQ = (V dp + gamma p dV) / (gamma - 1), by the midpoint of each interval.
    let mut q = 0.0;
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let (pm, vm) = (0.5 * (p[k] + p[k + 1]), 0.5 * (v[k] + v[k + 1]));
        q += (vm * (p[k + 1] - p[k]) + gamma * pm * (v[k + 1] - v[k])) / (gamma - 1.0);
        worst = worst.max((q - point.heat_per_cycle * wiebe(phi(k + 1))).abs());
    }
    println!(
        "heat released {q:.6} J of {:.6} J (Wiebe at BDC {:.6}); largest deviation {worst:.2e} J",
        point.heat_per_cycle,
        point.heat_per_cycle * wiebe(PI)
    );
    // The midpoint rule's O(h²) over the closed part at this 0.01°, and the pressure grid's
    // interpolation: within 1e-7 of the heat, ten times what they are.
    assert!(worst < 1e-7 * point.heat_per_cycle, "{worst:e}");
}

#[test]
fn the_mean_indicated_torque_is_the_loop_integral_of_p_dv() {
    let spec = example();
    let engine = Engine::new(spec.clone());
    for throttle in [0.0, 0.4, 1.0] {
        let point = engine.operating_point(throttle, true);
        let n = 14400;
        let crankcase = spec.gas.crankcase_pressure;
        // W_i = int p dV over the cycle of cylinder 1, dV by a central difference of V.
        let h = 4.0 * PI / n as f64;
        let work_density: Vec<f64> = angles(n)
            .map(|a| {
                let dv = (volume(&spec, a + 1e-5) - volume(&spec, a - 1e-5)) / 2e-5;
                engine.cylinder_pressure(&point, 0, a).0 * dv
            })
            .collect();
        let work = periodic_simpson(&work_density, 4.0 * PI);
        let gas: Vec<f64> = angles(n)
            .map(|a| engine.torque(&point, a, 300.0).gas)
            .collect();
        let mean = periodic_simpson(&gas, 4.0 * PI) / (4.0 * PI);
        let expected = spec.geometry.cylinders as f64 * work / (4.0 * PI);
        println!(
            "throttle {throttle}: mean gas torque {mean:.6} N·m, n W_i / 4pi {expected:.6} (h {h:.1e}, crankcase {crankcase})"
        );
        assert!(
            (mean - expected).abs() < 1e-6 * expected.abs().max(1.0),
            "{mean} vs {expected}"
        );
    }
}

#[test]
fn the_torque_of_equal_cylinders_repeats_every_180_degrees_of_an_inline_four() {
    let engine = Engine::new(example());
    let point = engine.operating_point(0.7, true);
    for k in 0..200 {
        let a = 0.0314 * k as f64;
        let t0 = engine.torque(&point, a, 250.0);
        let t1 = engine.torque(&point, a + PI, 250.0);
        let t2 = engine.torque(&point, a + 3.0 * PI, 250.0);
        for (x, y) in [(t0.total, t1.total), (t0.total, t2.total)] {
            assert!((x - y).abs() < 1e-9 * (1.0 + x.abs()), "{a}: {x} vs {y}");
        }
    }
}

#[test]
fn the_torques_derivatives_are_those_of_its_values() {
    let engine = Engine::new(example());
    let g = &engine.spec().geometry;
    for k in 0..100 {
        // Away from the kinks at the dead centres (multiples of pi).
        let phi = 0.1 + 0.0613 * k as f64;
        let e = 1e-5;
        let (a, b, t) = (g.travel(phi - e), g.travel(phi + e), g.travel(phi));
        for (name, fd, exact) in [
            ("s'", (b.s - a.s) / (2.0 * e), t.ds),
            ("s''", (b.ds - a.ds) / (2.0 * e), t.d2s),
            ("s'''", (b.d2s - a.d2s) / (2.0 * e), t.d3s),
        ] {
            assert!(
                (fd - exact).abs() < 1e-8 * g.stroke,
                "{name} at {phi}: {fd} vs {exact}"
            );
        }
    }
    for fired in [false, true] {
        let point = engine.operating_point(0.6, fired);
        for k in 0..300 {
            let theta = 0.05 + 0.0417 * k as f64;
            if (theta / PI - (theta / PI).round()).abs() < 1e-3 {
                continue;
            }
            let speed = 220.0;
            let t = engine.torque(&point, theta, speed);
            let (e, de) = (1e-6, 1e-4);
            let by_angle = (engine.torque(&point, theta + e, speed).total
                - engine.torque(&point, theta - e, speed).total)
                / (2.0 * e);
            let by_speed = (engine.torque(&point, theta, speed + de).total
                - engine.torque(&point, theta, speed - de).total)
                / (2.0 * de);
            assert!(
                (by_angle - t.by_angle).abs() < 1e-5 * (1.0 + t.by_angle.abs()),
                "dT/dtheta at {theta}: {by_angle} vs {}",
                t.by_angle
            );
            assert!(
                (by_speed - t.by_speed).abs() < 1e-6 * (1.0 + t.by_speed.abs()),
                "dT/domega at {theta}: {by_speed} vs {}",
                t.by_speed
            );
        }
    }
}

#[test]
fn the_example_engine_is_a_plausible_1600() {
    let engine = Engine::new(example());
    let full = engine.operating_point(1.0, true);
    let speed = 4000.0 * PI / 30.0;
    let cycle = engine.cycle(&full, speed, 1.0);
    let litres = engine.spec().geometry.displacement() * 1e3;
    println!(
        "full load at 4000 rpm: {:.1} N·m ({:.0} N·m/l), IMEP {:.2} bar, FMEP {:.2} bar, peak {:.1} bar",
        cycle.mean_torque,
        cycle.mean_torque / litres,
        cycle.imep / 1e5,
        cycle.fmep / 1e5,
        full.peak_pressure / 1e5
    );
    // The reference ranges of the project for a 1.4 - 2.0 l naturally aspirated inline four.
    assert!((85.0..=105.0).contains(&(cycle.mean_torque / litres)));
    assert!((60e5..=100e5).contains(&full.peak_pressure));
    assert!((0.4e5..=1.5e5).contains(&cycle.fmep));
    // Firing at crank angle 0: cylinder 1 at its firing TDC, cylinder 3 half a revolution on.
    let firing: Vec<f64> = engine
        .firing_angles()
        .iter()
        .map(|a| a.to_degrees())
        .collect();
    let expected = [0.0, 540.0, 180.0, 360.0];
    for (a, b) in firing.iter().zip(expected) {
        assert!((a - b).abs() < 1e-9, "{firing:?}");
    }
}

#[test]
fn a_bad_engine_file_is_refused_naming_its_section_and_field() {
    let base = driveline::io::engine_file::DEFAULT_ENGINE_TOML;
    for (from, to, message) in [
        (
            "cylinders = 4",
            "cylinders = 0",
            "[geometry]: field 'cylinders': 0: must be 1 to 24",
        ),
        (
            "bore = 0.079",
            "bore = -0.079",
            "[geometry]: field 'bore': -0.079: must be > 0",
        ),
        (
            "bore = 0.079",
            "bor = 0.079",
            "[geometry]: unknown field `bor`",
        ),
        (
            "bore = 0.079",
            "",
            "[geometry]: field 'bore': missing (required)",
        ),
        (
            "firing_order = [1, 3, 4, 2]",
            "firing_order = [1, 3, 3, 2]",
            "[geometry]: field 'firing_order': [1, 3, 3, 2]: must hold each cylinder 1..4 once",
        ),
        ("gamma = 1.32", "gamma = \"1.32\"", "[gas]: field 'gamma':"),
        (
            "duration_deg = 50.0",
            "duration_deg = 250.0",
            "[combustion]: field 'duration_deg': 250: must be > 0 and end by the BDC",
        ),
        (
            "a = 0.2e5",
            "a = -1.0",
            "[friction]: field 'a': -1: must be >= 0",
        ),
        (
            "format = \"engine-model/1\"",
            "format = \"engine-model/2\"",
            "field 'format': expected \"engine-model/1\", found \"engine-model/2\"",
        ),
        ("[friction]", "[friktion]", "[friction]: missing (required)"),
    ] {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let error = EngineFile::from_toml_str(&text, "car.toml")
            .unwrap_err()
            .to_string();
        assert!(error.starts_with("car.toml: "), "{error}");
        assert!(error.contains(message), "{from} -> {to}: {error}");
    }
}

#[test]
fn a_pressure_trace_replaces_the_fired_model() {
    let spec = example();
    let engine = Engine::new(spec.clone());
    let point = engine.operating_point(1.0, true);
    // The model's own cycle every 0.25°, written as a trace.
    let dir = std::env::temp_dir().join(format!("driveline-engine-trace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut csv = String::from("crank_angle_deg,pressure_pa\n");
    for k in 0..2880 {
        let a = 0.25 * k as f64;
        let p = engine.cylinder_pressure(&point, 0, a.to_radians()).0;
        csv.push_str(&format!("{a},{p}\n"));
    }
    std::fs::write(dir.join("trace.csv"), csv).unwrap();
    let text = driveline::io::engine_file::DEFAULT_ENGINE_TOML.replacen(
        "name = ",
        "pressure_trace = \"trace.csv\"\nname = ",
        1,
    );
    std::fs::write(dir.join("engine.toml"), text).unwrap();
    let traced = Engine::new(EngineFile::from_path(&dir.join("engine.toml")).unwrap());
    let traced_point = traced.operating_point(0.2, true);
    let speed = 300.0;
    let model = engine.cycle(&point, speed, 1.0);
    let from_trace = traced.cycle(&traced_point, speed, 1.0);
    println!(
        "mean torque: model {:.4} N·m, trace {:.4} N·m",
        model.mean_torque, from_trace.mean_torque
    );
    // The trace is read by cubic Hermite with centred-difference slopes (O(h²) slopes): at
    // 0.25° within 1e-3 of the cycle's mean; the pressure jump at the BDC of expansion is
    // smoothed over one interval of the trace, where the gas torque's lever s' is near zero.
    assert!((model.mean_torque - from_trace.mean_torque).abs() < 1e-3 * model.mean_torque);
    // The trace's peak is its largest sample; throttle does not scale a measured trace.
    assert!((traced_point.peak_pressure - point.peak_pressure).abs() < 1e-3 * point.peak_pressure);
    std::fs::write(dir.join("trace.csv"), "a,p\n0,1e5\n10,2e5\n5,1e5\n20,1e5\n").unwrap();
    let error = EngineFile::from_path(&dir.join("engine.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("trace.csv: [pressure_trace]: line 4: angle 5: the angles must ascend"),
        "{error}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

fn driveline(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_driveline"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The JSON of `driveline engine` holds what another tool needs to recompute it: the gas torque
/// from its cylinder pressures, the geometry and firing angles it echoes.
#[test]
fn the_engine_command_json_recomputes_from_what_it_echoes() {
    let (ok, out, err) = driveline(&["engine", "--rpm", "3000", "--throttle", "0.6", "--json"]);
    assert!(ok, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let list = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let g = &j["geometry"];
    let (bore, stroke, conrod) = (
        g["bore"].as_f64().unwrap(),
        g["stroke"].as_f64().unwrap(),
        g["conrod"].as_f64().unwrap(),
    );
    let firing = list(&g["firing_angles_deg"]);
    assert_eq!(firing, vec![0.0, 540.0, 180.0, 360.0]);
    let crankcase = j["gas"]["crankcase_pressure_pa"].as_f64().unwrap();
    let angles = list(&j["crank_angle_deg"]);
    assert_eq!(angles.len(), 720);
    let pressures: Vec<Vec<f64>> = j["cylinder_pressure"]
        .as_array()
        .unwrap()
        .iter()
        .map(list)
        .collect();
    let gas = list(&j["gas_torque"]);
    let (r, area) = (0.5 * stroke, PI * bore * bore / 4.0);
    for (k, a) in angles.iter().enumerate() {
        let expected: f64 = (0..4)
            .map(|c| {
                let phi = (a - firing[c]).to_radians();
                let (sin, cos) = phi.sin_cos();
                let ds = r * sin + r * r * sin * cos / (conrod * conrod - (r * sin).powi(2)).sqrt();
                (pressures[c][k] - crankcase) * area * ds
            })
            .sum();
        assert!(
            (gas[k] - expected).abs() < 1e-9 * (1.0 + expected.abs()),
            "{a}°: {} vs {expected}",
            gas[k]
        );
    }
    let torque = list(&j["torque"]);
    let parts: Vec<f64> = (0..720)
        .map(|k| gas[k] + list(&j["inertia_torque"])[k] + list(&j["friction_torque"])[k])
        .collect();
    for (t, p) in torque.iter().zip(&parts) {
        assert!((t - p).abs() < 1e-9 * (1.0 + t.abs()));
    }
    let mean = torque.iter().sum::<f64>() / 720.0;
    assert!((j["mean_torque"].as_f64().unwrap() - mean).abs() < 1e-9 * mean.abs());
    let displacement = 4.0 * area * stroke;
    let imep = j["imep_pa"].as_f64().unwrap();
    let mean_gas = gas.iter().sum::<f64>() / 720.0;
    assert!((imep * displacement / (4.0 * PI) - mean_gas).abs() < 1e-9 * mean_gas);
    let orders = j["orders"].as_array().unwrap();
    assert_eq!(orders.len(), 24);
    assert_eq!(orders[3]["order"].as_f64(), Some(2.0));
    // Order 2 rebuilt from the samples here.
    let (mut re, mut im) = (0.0, 0.0);
    for (k, t) in torque.iter().enumerate() {
        let x = 2.0 * angles[k].to_radians();
        re += t * x.sin() / 360.0;
        im += t * x.cos() / 360.0;
    }
    let amplitude = orders[3]["amplitude"].as_f64().unwrap();
    let phase = orders[3]["phase_rad"].as_f64().unwrap();
    assert!((amplitude - re.hypot(im)).abs() < 1e-9 * amplitude);
    // a sin(x + phase) = a cos(phase) sin x + a sin(phase) cos x
    assert!((amplitude * phase.cos() - re).abs() < 1e-9 * amplitude);
    assert!((amplitude * phase.sin() - im).abs() < 1e-9 * amplitude);
    assert!(j["combustion"]["heat_per_cycle_j"].as_f64().unwrap() > 0.0);
    let (ok, out, _) = driveline(&["engine", "--motored", "--json"]);
    assert!(ok);
    let motored: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        motored["combustion"]["heat_per_cycle_j"].as_f64(),
        Some(0.0)
    );
    assert!(
        motored["mean_torque"].as_f64().unwrap() < 0.0,
        "a motored engine absorbs torque"
    );
}

#[test]
fn the_engine_command_refuses_bad_arguments_naming_them() {
    for (args, message) in [
        (
            &["engine", "--throttle", "1.5"][..],
            "--throttle 1.5: must lie in [0, 1]",
        ),
        (
            &["engine", "--rpm=-10"][..],
            "--rpm -10: must be a speed from 0 to 30000 rpm",
        ),
        (
            &["engine", "--resolution", "7"][..],
            "--resolution 7: must divide 720°",
        ),
        (
            &["engine", "--resolution", "20"][..],
            "--resolution 20: must divide 720°",
        ),
        (
            &["engine", "no-such-engine.toml"][..],
            "no-such-engine.toml: cannot read",
        ),
    ] {
        let (ok, _, err) = driveline(args);
        assert!(!ok, "{args:?}");
        assert!(err.contains(message), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

#[test]
fn the_engine_map_is_the_mean_torque_of_each_point() {
    let (ok, out, err) = driveline(&["engine", "--map", "--json"]);
    assert!(ok, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let engine = Engine::new(example());
    let rpm = j["rpm"].as_array().unwrap();
    let throttle = j["throttle"].as_array().unwrap();
    for (i, x) in throttle.iter().enumerate() {
        let point = engine.operating_point(x.as_f64().unwrap(), true);
        for (k, n) in rpm.iter().enumerate() {
            let speed = n.as_f64().unwrap() * PI / 30.0;
            let expected = engine.cycle(&point, speed, 1.0).mean_torque;
            // serde_json reads floats to within one unit of the last place.
            let read = j["mean_torque"][i][k].as_f64().unwrap();
            assert!((read - expected).abs() <= 2.0 * f64::EPSILON * expected.abs());
        }
    }
    // More throttle, more torque; more speed, more friction.
    let t = |i: usize, k: usize| j["mean_torque"][i][k].as_f64().unwrap();
    assert!(t(4, 0) > t(0, 0) && t(4, 0) > t(4, 10));
}

/// Every numeric field of every section of the example engine set in turn to -1, 0, 1e100,
/// 1e300, a string, or removed: each mutant is refused with one line naming the file, the
/// section and the field (as the field at fault, or in the relation it breaks: a stroke longer
/// than twice the rod names both), or builds and gives a finite cycle (torques, pressures,
/// their derivatives) at 800 and 6000 rpm, fired and motored; nothing panics.
#[test]
fn mutated_engine_files_run_finite_or_are_refused_naming_the_field() {
    let base: toml::Table =
        toml::from_str(driveline::io::engine_file::DEFAULT_ENGINE_TOML).unwrap();
    let values: [(&str, Option<toml::Value>); 6] = [
        ("negative", Some(toml::Value::Float(-1.0))),
        ("zero", Some(toml::Value::Float(0.0))),
        ("large", Some(toml::Value::Float(1e100))),
        ("huge", Some(toml::Value::Float(1e300))),
        ("string", Some(toml::Value::String("x".into()))),
        ("removed", None),
    ];
    let (mut ran, mut refused) = (0, 0);
    for (section, table) in &base {
        let Some(table) = table.as_table() else {
            continue;
        };
        for field in table.keys() {
            for (what, value) in &values {
                let mut mutant = base.clone();
                let target = mutant[section].as_table_mut().unwrap();
                match value {
                    Some(v) => {
                        target.insert(field.clone(), v.clone());
                    }
                    None => {
                        target.remove(field);
                    }
                }
                let text = toml::to_string(&mutant).unwrap();
                let label = format!("[{section}] {field} {what}");
                let result = std::panic::catch_unwind(|| {
                    EngineFile::from_toml_str(&text, "engine.toml").map(|spec| {
                        let engine = Engine::new(spec);
                        let mut finite = true;
                        for fired in [true, false] {
                            let point = engine.operating_point(0.7, fired);
                            for rpm in [800.0, 6000.0] {
                                let cycle = engine.cycle(&point, rpm * PI / 30.0, 2.0);
                                finite &= cycle.mean_torque.is_finite()
                                    && cycle.torque.iter().all(|t| {
                                        [t.total, t.by_angle, t.by_speed]
                                            .iter()
                                            .all(|x| x.is_finite())
                                    })
                                    && cycle
                                        .cylinder_pressure
                                        .iter()
                                        .flatten()
                                        .all(|p| p.is_finite());
                            }
                        }
                        finite
                    })
                });
                match result {
                    Err(_) => panic!("{label}: panicked"),
                    Ok(Ok(finite)) => {
                        assert!(finite, "{label}: accepted, but its cycle is not finite");
                        ran += 1;
                    }
                    Ok(Err(e)) => {
                        let message = e.to_string();
                        assert!(
                            message.starts_with(&format!("engine.toml: [{section}]: "))
                                && message.contains(field.as_str())
                                && message.lines().count() == 1,
                            "{label}: {message}"
                        );
                        refused += 1;
                    }
                }
            }
        }
    }
    eprintln!("{ran} mutants ran, {refused} refused");
    assert!(ran > 0 && refused > 0);
}
