//! Frequency layer: modal superposition against the direct solve, closed forms of a single
//! degree of freedom, run-up peaks at the critical speeds, error messages.

use driveline::assembly::Assembly;
use driveline::frequency::runup::{Runup, RunupSpec};
use driveline::frequency::{
    self, ForcedResponse, FrequencyError, HarmonicOptions, Method, harmonic,
};
use driveline::io::parse_frequencies;
use driveline::laws::Configuration;
use driveline::modal;
use driveline::model::Model;
use faer::c64;
use std::f64::consts::PI;
use std::path::Path;

fn example(name: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    Model::from_path(&path).unwrap()
}

fn options(method: Method, zeta: f64) -> HarmonicOptions {
    HarmonicOptions {
        modal_damping: zeta,
        method,
        modes: None,
    }
}

/// Largest difference between the modal and direct complex amplitudes at every node, relative
/// to the largest direct amplitude, over the frequencies.
fn modal_vs_direct(model: &Model, configuration: &str, zeta: f64, frequencies: &[f64]) -> f64 {
    let asm = Assembly::new(model).unwrap();
    let cfg = Configuration::parse(&asm, configuration).unwrap();
    let n = asm.dofs.len();
    let outputs: Vec<usize> = (0..n).collect();
    // Two excitation points at once: the input and the last model node.
    let excitation = [(asm.input, 100.0), (model.nodes.len() - 1, -30.0)];
    let mut by_modes = ForcedResponse::new(
        &asm,
        &cfg,
        &options(Method::Modal, zeta),
        &excitation,
        &outputs,
    )
    .unwrap();
    let mut direct = ForcedResponse::new(
        &asm,
        &cfg,
        &options(Method::Direct, zeta),
        &excitation,
        &outputs,
    )
    .unwrap();
    let (mut a, mut b) = (vec![c64::new(0.0, 0.0); n], vec![c64::new(0.0, 0.0); n]);
    let mut worst = 0.0f64;
    for &f in frequencies {
        by_modes.solve(f, &mut a).unwrap();
        direct.solve(f, &mut b).unwrap();
        let scale = b.iter().fold(0.0f64, |m, x| m.max(x.norm()));
        let diff = a
            .iter()
            .zip(&b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).norm()));
        if diff / scale > 1e-6 {
            println!(
                "  {f} Hz: {:.2e} (largest amplitude {scale:.3e})",
                diff / scale
            );
        }
        worst = worst.max(diff / scale);
    }
    worst
}

/// Frequencies around and between the natural frequencies of a configuration.
fn sweep_frequencies(model: &Model, configuration: &str, at_resonance: bool) -> Vec<f64> {
    let asm = Assembly::new(model).unwrap();
    let cfg = Configuration::parse(&asm, configuration).unwrap();
    let hz = modal::solve(&asm, &cfg, None).unwrap().frequencies_hz();
    let mut list = vec![0.05, 0.5, 3.0];
    for &f in hz.iter().filter(|&&f| f > 0.1 && f < 500.0) {
        list.extend([f * 0.97, f * 1.01]);
        if at_resonance {
            list.push(f);
        }
    }
    list
}

#[test]
fn modal_superposition_matches_direct_solve_on_the_example_models() {
    for (file, configuration) in [
        ("compact_fwd_car.toml", "clutch=drive2"),
        ("light_van.toml", ""),
        ("paper_test_rig.toml", "clutch=drive2"),
    ] {
        let model = example(file);
        // With modal damping and the elements' dampers, then the elements' dampers alone (the
        // projected damping is non-diagonal: this checks the Woodbury correction on its own).
        // Without modal damping, modes the elements hardly damp are nearly singular exactly at
        // resonance (condition ~ 1/damping: neither solver reaches 1e-6 there), so that sweep
        // stays 1-3% off the natural frequencies.
        for zeta in [0.05, 0.0] {
            let frequencies = sweep_frequencies(&model, configuration, zeta > 0.0);
            let e = modal_vs_direct(&model, configuration, zeta, &frequencies);
            println!("{file} zeta {zeta}: relative difference {e:.2e}");
            assert!(e < 1e-6, "{file}, zeta {zeta}: relative difference {e:e}");
        }
    }
}

const SDOF: &str = r#"
format = "driveline-model/1"
name = "sdof"
[[node]]
name = "disc"
inertia = 0.5
[[element]]
type = "spring"
name = "spring"
nodes = ["disc"]
stiffness = 2000.0
DAMPING
"#;

/// Golden-section search for the maximum of `g` on [a, b].
fn argmax(mut g: impl FnMut(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    while b - a > 1e-10 * b {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if g(c) > g(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

#[test]
fn single_degree_of_freedom_matches_the_closed_form() {
    let (j, k): (f64, f64) = (0.5, 2000.0);
    let zeta = 0.2;
    let c = 2.0 * zeta * (k * j).sqrt();
    let omega_n = (k / j).sqrt();
    let f_n = omega_n / (2.0 * PI);
    let amplitude = 7.0;
    // The same damping once as an element damper, once as the modal ratio (one mode: C_modal =
    // J phi 2 zeta omega_n phi J = c).
    let cases = [
        (SDOF.replace("DAMPING", &format!("damping = {c}")), 0.0),
        (SDOF.replace("DAMPING", ""), zeta),
    ];
    for (text, modal_zeta) in &cases {
        let model = Model::from_toml_str(text, "sdof.toml").unwrap();
        let asm = Assembly::new(&model).unwrap();
        let cfg = Configuration::default_for(&asm);
        for method in [Method::Modal, Method::Direct] {
            let opts = options(method, *modal_zeta);
            let freqs: Vec<f64> = (1..=200).map(|i| 0.1 * i as f64).collect();
            let r = harmonic(&asm, &cfg, &opts, 0, amplitude, &freqs).unwrap();
            for (i, &f) in freqs.iter().enumerate() {
                let w = 2.0 * PI * f;
                // X = A / (k - J w² + i c w); speed = i w X.
                let x = c64::new(amplitude, 0.0) / c64::new(k - j * w * w, c * w);
                let v = c64::new(0.0, w) * x;
                let (a, p) = (r.speed_amplitude[0][i], r.phase_rad[0][i]);
                assert!(
                    (a - v.norm()).abs() <= 1e-12 * v.norm(),
                    "{method:?} {f}: {a} {v}"
                );
                assert!((p - v.arg()).abs() <= 1e-12, "{method:?} {f}: phase {p}");
            }
            // Speed amplitude w A / |k - J w² + i c w| = A / sqrt((k/w - J w)² + c²): largest at
            // w = w_n exactly, where it is A / c and the speed is in phase with the torque.
            // The displacement amplitude peaks lower, at w_n sqrt(1 - 2 zeta²).
            let mut unit = ForcedResponse::new(&asm, &cfg, &opts, &[(0, amplitude)], &[0]).unwrap();
            let mut out = [c64::new(0.0, 0.0)];
            let mut at = |f: f64| {
                unit.solve(f, &mut out).unwrap();
                out[0]
            };
            let speed_peak = argmax(|f| 2.0 * PI * f * at(f).norm(), 0.5 * f_n, 2.0 * f_n);
            assert!(
                (speed_peak / f_n - 1.0).abs() < 1e-7,
                "speed peak {speed_peak} vs {f_n}"
            );
            let (a, p) = frequency::speed(omega_n, at(f_n));
            assert!((a - amplitude / c).abs() < 1e-12 * a && p.abs() < 1e-12);
            let disp_peak = argmax(|f| at(f).norm(), 0.5 * f_n, 2.0 * f_n);
            let expected = f_n * (1.0 - 2.0 * zeta * zeta).sqrt();
            assert!(
                (disp_peak / expected - 1.0).abs() < 1e-7,
                "{disp_peak} vs {expected}"
            );
        }
    }
}

const FREE_PAIR: &str = r#"
format = "driveline-model/1"
name = "free_pair"
[[node]]
name = "a"
inertia = 0.2
[[node]]
name = "b"
inertia = 0.6
[[element]]
type = "spring"
name = "k"
nodes = ["a", "b"]
stiffness = 3000.0
"#;

#[test]
fn free_pair_matches_the_closed_form_down_the_mass_line() {
    // J_a - k - J_b, free-free, torque A cos(w t) on a, modal damping zeta on the elastic mode
    // only. Closed form by modes: rigid phi_0 = (1, 1)/sqrt(J), J = J_a + J_b; elastic
    // omega_1² = k J / (J_a J_b), phi_1 = (J_b, -J_a) / sqrt(J_a J_b J):
    // X_a = A / (-w² J) + A J_b / (J_a J (omega_1² - w² + 2 i zeta omega_1 w)).
    // As w -> 0 the speed follows the mass line A / (J w), lagging the torque by 90 degrees.
    let (ja, jb, k, zeta, amplitude): (f64, f64, f64, f64, f64) = (0.2, 0.6, 3000.0, 0.05, 2.0);
    let j = ja + jb;
    let w1 = (k * j / (ja * jb)).sqrt();
    let model = Model::from_toml_str(FREE_PAIR, "pair.toml").unwrap();
    let asm = Assembly::new(&model).unwrap();
    let cfg = Configuration::default_for(&asm);
    let f1 = w1 / (2.0 * PI);
    let freqs = [1e-3 * f1, 1e-2 * f1, 0.5 * f1, f1, 3.0 * f1];
    for method in [Method::Modal, Method::Direct] {
        let r = harmonic(&asm, &cfg, &options(method, zeta), 0, amplitude, &freqs).unwrap();
        for (i, &f) in freqs.iter().enumerate() {
            let w = 2.0 * PI * f;
            let x = c64::new(-amplitude / (w * w * j), 0.0)
                + c64::new(amplitude * jb / (ja * j), 0.0)
                    / c64::new(w1 * w1 - w * w, 2.0 * zeta * w1 * w);
            let v = c64::new(0.0, w) * x;
            let (a, p) = (r.speed_amplitude[0][i], r.phase_rad[0][i]);
            assert!(
                (a / v.norm() - 1.0).abs() < 1e-9,
                "{method:?} {f} Hz: {a} vs {}",
                v.norm()
            );
            assert!(
                (p - v.arg()).abs() < 1e-9,
                "{method:?} {f} Hz: phase {p} vs {}",
                v.arg()
            );
        }
        // The lowest frequency is on the mass line, less the elastic mode's static compliance:
        // speed / (A / (J w)) = 1 - (J_b / J_a) (w / w1)² to first order, phase -pi/2 to
        // 2 zeta (J_b / J_a) (w / w1)³.
        let w = 2.0 * PI * freqs[0];
        let mass_line = amplitude / (j * w);
        let expected = 1.0 - (jb / ja) * (w / w1).powi(2);
        assert!((r.speed_amplitude[0][0] / mass_line - expected).abs() < 1e-9);
        assert!((r.phase_rad[0][0] + PI / 2.0).abs() < 1e-9);
    }
}

#[test]
fn runup_peaks_at_the_critical_speed_of_the_dominant_mode() {
    let model = example("paper_test_rig.toml");
    let asm = Assembly::new(&model).unwrap();
    let cfg = Configuration::parse(&asm, "clutch=drive2").unwrap();
    let modes = modal::solve(&asm, &cfg, None).unwrap();
    let hz = modes.frequencies_hz();
    // Modes 1-4 of the rig (filter, drive shaft, Hooke's joint, gear rattle) by orders 1, 2 and
    // 4, each observed at the node with the largest share of the mode's kinetic energy.
    for (mode, order) in [
        (1usize, 1.0),
        (2, 2.0),
        (2, 4.0),
        (3, 2.0),
        (4, 2.0),
        (4, 1.0),
    ] {
        let shape = modes.full_shape(&asm, mode);
        let energy = modal::mode_energy(&asm, &cfg, &shape, modes.eigenvalues[mode]);
        let dominant = (0..shape.len())
            .max_by(|&a, &b| energy.kinetic[a].total_cmp(&energy.kinetic[b]))
            .unwrap();
        let node = &asm.dofs[dominant].name;
        println!(
            "mode {mode}: {node} holds {:.0}% of the kinetic energy",
            100.0 * energy.kinetic[dominant]
        );
        let f_i = hz[mode];
        let critical = 60.0 * f_i / order;
        // The other modes' contributions move the peak off 60 f_i / k by O(zeta²) (0.44% for
        // mode 2 at zeta = 0.02, 0.03% at 0.005 on this rig): zeta = 0.005 and a resolution of
        // 0.1% keep that shift below one step. The sweep spans +-10%, clear of the next modes.
        let step = 1e-3 * critical;
        let text = format!(
            r#"
format = "driveline-runup/1"
rpm_min = {}
rpm_max = {}
rpm_step = {step}
outputs = ["{node}"]
modal_damping = 0.005
configuration = "clutch=drive2"
[excitation]
node = "flywheel"
orders = [ {{ order = {order}, amplitude = 10.0 }} ]
"#,
            0.9 * critical,
            1.1 * critical
        );
        let spec = RunupSpec::from_toml_str(&text, "test.toml").unwrap();
        let result = Runup::new(&asm, &spec).unwrap().sweep().unwrap();
        let curve = &result.amplitude[0][0];
        let peak = (0..curve.len())
            .max_by(|&a, &b| curve[a].total_cmp(&curve[b]))
            .unwrap();
        let rpm = result.rpm[peak];
        println!("mode {mode} {f_i:.3} Hz order {order}: peak {rpm} rpm, critical {critical:.2}");
        assert!(peak > 0 && peak + 1 < curve.len(), "peak inside the sweep");
        assert!((rpm - critical).abs() <= step, "peak {rpm} vs {critical}");
    }
}

#[test]
fn bad_input_gets_errors_naming_the_field() {
    let model = example("compact_fwd_car.toml");
    let asm = Assembly::new(&model).unwrap();
    let e = frequency::node_index(&asm, "--at", "crank_pulley").unwrap_err();
    assert_eq!(e.to_string(), "field '--at': unknown node 'crank_pulley'");
    let e = parse_frequencies("--frequencies", "10,abc,30").unwrap_err();
    assert_eq!(
        e.to_string(),
        "field '--frequencies': cannot read 'abc': not a finite number"
    );
    let e = parse_frequencies("--frequencies", "10:5:1").unwrap_err();
    assert!(e.to_string().contains("F2 must not be below F1"), "{e}");
    let e = parse_frequencies("--frequencies", "1:5").unwrap_err();
    assert!(e.to_string().contains("F1:F2:STEP"), "{e}");
    let e = parse_frequencies("--frequencies", "0,10").unwrap_err();
    assert!(matches!(e, FrequencyError::NotPositive { value, .. } if value == 0.0));
    assert!(
        e.to_string()
            .starts_with("field '--frequencies': frequency 0 Hz is not positive")
    );
    let e = parse_frequencies("--frequencies", "-5:10:5").unwrap_err();
    assert!(
        e.to_string().contains("frequency -5 Hz is not positive"),
        "{e}"
    );
    assert_eq!(
        parse_frequencies("f", "10:20:2.5").unwrap(),
        vec![10.0, 12.5, 15.0, 17.5, 20.0]
    );
    let e = Method::parse("--method", "fast").unwrap_err();
    assert_eq!(
        e.to_string(),
        "field '--method': method 'fast' is not 'modal' or 'direct'"
    );
    let cfg = Configuration::default_for(&asm);
    let e = harmonic(&asm, &cfg, &options(Method::Modal, -0.1), 0, 1.0, &[10.0]).unwrap_err();
    assert!(e.to_string().starts_with("field 'modal_damping':"), "{e}");

    let good = r#"
format = "driveline-runup/1"
rpm_min = 300.0
rpm_max = 3000.0
rpm_step = 10.0
outputs = ["flywheel"]
modal_damping = 0.05
[excitation]
orders = [ { order = 2.0, amplitude = [[300.0, 20.0], [3000.0, 80.0]] } ]
"#;
    let spec = RunupSpec::from_toml_str(good, "s.toml").unwrap();
    assert_eq!(spec.rpm.len(), 271);
    let check = |from: &str, to: &str, message: &str| {
        let text = good.replace(from, to);
        let e = RunupSpec::from_toml_str(&text, "s.toml").unwrap_err();
        assert!(
            e.to_string().contains(message),
            "{e}\n  expected: {message}"
        );
    };
    check(
        "driveline-runup/1",
        "driveline-scenario/1",
        "s.toml: field 'format': expected \"driveline-runup/1\", found \"driveline-scenario/1\"",
    );
    check(
        "rpm_step = 10.0",
        "rpm_stp = 10.0",
        "unknown field `rpm_stp`",
    );
    check(
        "rpm_step = 10.0",
        "",
        "field 'rpm_step': give exactly one of rpm_step and count",
    );
    check(
        "rpm_step = 10.0",
        "rpm_step = -1.0",
        "field 'rpm_step': -1 must be positive",
    );
    check(
        "rpm_min = 300.0",
        "rpm_min = 0.0",
        "field 'rpm_min': 0 must be positive",
    );
    check(
        "order = 2.0",
        "order = -2.0",
        "field 'excitation.orders[0].order'",
    );
    check(
        "[3000.0, 80.0]",
        "[200.0, 80.0]",
        "field 'excitation.orders[0].amplitude': rpm 200 after 300",
    );
    check(
        "[[300.0, 20.0], [3000.0, 80.0]]",
        "\"big\"",
        "expected a number (N·m) or a table",
    );
    check(
        "modal_damping = 0.05",
        "modal_damping = -1.0",
        "field 'modal_damping'",
    );
    check("outputs = [\"flywheel\"]", "", "missing field `outputs`");
    let spec = RunupSpec::from_toml_str(&good.replace("\"flywheel\"", "\"fly\""), "s").unwrap();
    let e = Runup::new(&asm, &spec).unwrap_err();
    assert_eq!(e.to_string(), "field 'outputs': unknown node 'fly'");
}

#[test]
fn amplitude_tables_interpolate_linearly_and_hold_their_end_values() {
    use driveline::frequency::runup::Amplitude;
    let t = Amplitude::Table(vec![(1000.0, 10.0), (2000.0, 30.0), (3000.0, 0.0)]);
    assert_eq!(t.at(500.0), 10.0);
    assert_eq!(t.at(1500.0), 20.0);
    assert_eq!(t.at(2000.0), 30.0);
    assert_eq!(t.at(2750.0), 7.5);
    assert_eq!(t.at(4000.0), 0.0);
}

#[test]
fn harmonic_cli_prints_the_design_contract() {
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/compact_fwd_car.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_driveline"))
        .args([
            "harmonic",
            model.to_str().unwrap(),
            "--at",
            "flywheel",
            "--amplitude",
            "10",
        ])
        .args([
            "--frequencies",
            "5:15:5",
            "--modal-damping",
            "0.05",
            "--json",
        ])
        .args(["--configuration", "clutch=drive2"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["frequencies_hz"], serde_json::json!([5.0, 10.0, 15.0]));
    // Same numbers as the library, for every node.
    let model = example("compact_fwd_car.toml");
    let asm = Assembly::new(&model).unwrap();
    let cfg = Configuration::parse(&asm, "clutch=drive2").unwrap();
    let r = harmonic(
        &asm,
        &cfg,
        &options(Method::Modal, 0.05),
        0,
        10.0,
        &[5.0, 10.0, 15.0],
    )
    .unwrap();
    let response = v["response"].as_object().unwrap();
    assert_eq!(response.len(), asm.dofs.len());
    for (i, name) in r.nodes.iter().enumerate() {
        let a = response[name]["speed_amplitude"].as_array().unwrap();
        let p = response[name]["phase_rad"].as_array().unwrap();
        for k in 0..3 {
            // serde_json parses decimals to within one ulp (no float_roundtrip feature).
            let (x, y) = (a[k].as_f64().unwrap(), r.speed_amplitude[i][k]);
            assert!(
                (x - y).abs() <= 4.0 * f64::EPSILON * y.abs(),
                "{name}: {x} vs {y}"
            );
            let (x, y) = (p[k].as_f64().unwrap(), r.phase_rad[i][k]);
            assert!(
                (x - y).abs() <= 4.0 * f64::EPSILON * y.abs().max(1.0),
                "{name}: {x} vs {y}"
            );
        }
    }
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_driveline"))
        .args(["harmonic", "--amplitude", "1", "--frequencies", "-1,2"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("field '--frequencies': frequency -1 Hz is not positive"),
        "{err}"
    );
}
