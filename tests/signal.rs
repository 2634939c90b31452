//! Signal layer against a synthetic run-up: probe -> IAS demodulation -> order tracking, and the
//! error messages of bad input.

use driveline::signal::*;
use std::f64::consts::PI;

const RPM: f64 = 2.0 * PI / 60.0;
const TEETH: usize = 60;
const RIPPLE: f64 = 0.01;
const DURATION: f64 = 4.0;

/// Reference speed of the run-up, rad/s: 1200 -> 2400 rpm linearly over DURATION.
fn reference_speed(t: f64) -> f64 {
    (1200.0 + 1200.0 * t / DURATION) * RPM
}

/// d theta / dt = w_ref(t) (1 + RIPPLE sin(2 theta)): an order-2 ripple of amplitude
/// RIPPLE w_ref in the angle domain. RK4 with a 10 us step, returned as an angle history.
fn run_up() -> AngleHistory {
    let f = |t: f64, theta: f64| reference_speed(t) * (1.0 + RIPPLE * (2.0 * theta).sin());
    let dt = 1e-5;
    let steps = (DURATION / dt).round() as usize;
    let (mut theta, mut time, mut speed) = (
        0.0,
        Vec::with_capacity(steps + 1),
        Vec::with_capacity(steps + 1),
    );
    time.push(0.0);
    speed.push(f(0.0, 0.0));
    for i in 0..steps {
        let t = i as f64 * dt;
        let k1 = f(t, theta);
        let k2 = f(t + 0.5 * dt, theta + 0.5 * dt * k1);
        let k3 = f(t + 0.5 * dt, theta + 0.5 * dt * k2);
        let k4 = f(t + dt, theta + dt * k3);
        theta += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        time.push((i + 1) as f64 * dt);
        speed.push(f((i + 1) as f64 * dt, theta));
    }
    AngleHistory::from_speed(&time, &speed).unwrap()
}

/// Probe at 50 kHz, amplitude 1 V at 1200 rpm rising with speed, 0.05 V RMS noise.
fn noisy_probe(history: &AngleHistory) -> ProbeSignal {
    let options = ProbeOptions {
        reference_speed: Some(1200.0 * RPM),
        noise: 0.05,
        seed: 2024,
        ..ProbeOptions::new(TEETH, 50_000.0)
    };
    probe_signal(history, &options).unwrap()
}

/// Largest relative error of the order-2 amplitude against RIPPLE x mean block speed; orders 1
/// and 4 (absent from the signal) must stay below `side` x that amplitude.
fn order2_error(spectrum: &OrderSpectrum, side: f64) -> f64 {
    assert_eq!(spectrum.orders, vec![1.0, 2.0, 4.0]);
    spectrum
        .blocks
        .iter()
        .map(|b| {
            let expected = RIPPLE * b.rpm * RPM;
            assert!(
                b.amplitudes[0] < side * expected && b.amplitudes[2] < side * expected,
                "{b:?}"
            );
            (b.amplitudes[1] / expected - 1.0).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn run_up_is_demodulated_and_order_tracked() {
    let history = run_up();
    let probe = noisy_probe(&history);
    assert_eq!(probe.time.len(), 200_001);

    let ias = demodulate(&probe.time, &probe.voltage, &IasOptions::new(TEETH)).unwrap();
    // The estimated carrier range covers 1200 .. 2400 rpm (1200 .. 2400 Hz with 60 teeth).
    let (low, high) = ias.carrier_range;
    assert!(
        low < 1200.0 * 0.99 && low > 1000.0 && high > 2400.0 * 1.01 && high < 2600.0,
        "{low} {high}"
    );

    let mut hint = 0;
    let (mut sum, mut count, mut worst) = (0.0, 0, 0.0f64);
    let mut offsets = Vec::new();
    for ((t, w), a) in ias.time.iter().zip(&ias.speed).zip(&ias.angle) {
        let (angle, speed) = history.angle_and_speed(*t, &mut hint);
        assert!(
            (ias.rpm[count.min(ias.rpm.len() - 1)] - ias.speed[count.min(ias.rpm.len() - 1)] / RPM)
                .abs()
                < 1e-9
        );
        if *t < 0.2 || *t > DURATION - 0.2 {
            continue;
        }
        let e = w / speed - 1.0;
        sum += e * e;
        count += 1;
        worst = worst.max(e.abs());
        offsets.push(angle - a);
    }
    let rms = (sum / count as f64).sqrt();
    eprintln!("IAS: relative RMS speed error {rms:.3e}, worst {worst:.3e}, over {count} samples");
    assert!(rms < 1e-3, "relative RMS error {rms}");

    // The angle is the true angle less a whole number of tooth pitches, plus phase noise.
    let pitch = 2.0 * PI / TEETH as f64;
    let mean = offsets.iter().sum::<f64>() / offsets.len() as f64;
    assert!(
        ((mean / pitch) - (mean / pitch).round()).abs() < 0.01,
        "offset {} pitches",
        mean / pitch
    );
    let spread =
        (offsets.iter().map(|o| (o - mean).powi(2)).sum::<f64>() / offsets.len() as f64).sqrt();
    eprintln!("IAS: angle RMS deviation {spread:.3e} rad");
    // Phase noise of the band-limited analytic signal: 0.05 V over ~1 .. 2 V amplitude in a
    // ~1.6 kHz band of the 25 kHz Nyquist band, divided by Z = 60: about 2e-4 rad.
    assert!(spread < 3e-4, "angle spread {spread}");

    let options = OrderOptions {
        orders: vec![1.0, 2.0, 4.0],
        ..OrderOptions::default()
    };
    let demodulated = AngleHistory::from_speed(&ias.time, &ias.speed).unwrap();
    let from_ias = order_track(&demodulated, &options).unwrap();
    let from_truth = order_track(&history, &options).unwrap();
    // Just under 120 revolutions (the ripple lowers the mean speed by 5e-5): 14 blocks of 8,
    // also from the IAS record less its trimmed ends.
    assert_eq!(from_truth.blocks.len(), 14);
    assert_eq!(from_ias.blocks.len(), 14);
    // The true speed leaks only a little of its ramp into order 1 (Hann window); the demodulated
    // speed carries the probe noise, about 1 % of the ripple per order bin.
    let (e_ias, e_truth) = (
        order2_error(&from_ias, 0.05),
        order2_error(&from_truth, 0.01),
    );
    eprintln!(
        "orders: worst order-2 amplitude error {e_ias:.3e} (demodulated), {e_truth:.3e} (true speed)"
    );
    assert!(e_ias < 0.01 && e_truth < 0.01, "{e_ias} {e_truth}");
    let first = &from_truth.blocks[0];
    assert!(first.rpm > 1200.0 && first.rpm < 1300.0, "{}", first.rpm);
}

#[test]
fn hilbert_transform_of_sine_has_unit_magnitude() {
    let n = 4096;
    let w = 2.0 * PI * 37.0 / n as f64;
    let x: Vec<f64> = (0..n).map(|i| (w * i as f64).sin()).collect();
    let z = analytic_signal(&x).unwrap();
    for (i, v) in z.iter().enumerate() {
        assert!((v.norm() - 1.0).abs() < 1e-12, "|z| = {} at {i}", v.norm());
        let phase_error = (v.arg() - (w * i as f64 - 0.5 * PI)).rem_euclid(2.0 * PI);
        assert!(phase_error.min(2.0 * PI - phase_error) < 1e-12);
        assert!((v.re - x[i]).abs() < 1e-12);
    }
}

#[test]
fn pure_order_at_constant_mean_speed_gives_exact_amplitude() {
    // w(theta) = 150 + 2 sin(4 theta) sampled in the angle domain at 1024 points per revolution:
    // t(theta) = integral of d theta / w by Simpson's rule on a finer grid.
    let (w0, a, k) = (150.0, 2.0, 4.0);
    let per_rev = 1024;
    let revolutions = 40;
    let step = 2.0 * PI / per_rev as f64;
    let w = |theta: f64| w0 + a * (k * theta).sin();
    let mut time = vec![0.0];
    let mut angle = vec![0.0];
    for j in 0..per_rev * revolutions {
        let theta = j as f64 * step;
        let dt =
            step / 6.0 * (1.0 / w(theta) + 4.0 / w(theta + 0.5 * step) + 1.0 / w(theta + step));
        time.push(time[j] + dt);
        angle.push(theta + step);
    }
    let history = AngleHistory::from_angle(&time, &angle).unwrap();
    let options = OrderOptions {
        orders: vec![2.0, 4.0, 8.0],
        revolutions_per_block: 10,
        ..OrderOptions::default()
    };
    let spectrum = order_track(&history, &options).unwrap();
    assert_eq!(spectrum.blocks.len(), 4);
    let mean_rpm = (w0 * w0 - a * a).sqrt() / RPM;
    for b in &spectrum.blocks {
        assert!((b.amplitudes[1] - a).abs() < 1e-8 * a, "{:?}", b.amplitudes);
        assert!(
            b.amplitudes[0] < 1e-9 && b.amplitudes[2] < 1e-9,
            "{:?}",
            b.amplitudes
        );
        assert!(
            (b.rpm / mean_rpm - 1.0).abs() < 1e-9,
            "{} {mean_rpm}",
            b.rpm
        );
    }
}

#[test]
fn bad_input_is_named() {
    let options = IasOptions::new(TEETH);
    let message = |time: &[f64], v: &[f64]| demodulate(time, v, &options).unwrap_err().to_string();
    assert_eq!(message(&[], &[]), "the signal is empty");
    let time: Vec<f64> = (0..10).map(|i| i as f64 * 1e-4).collect();
    assert_eq!(
        message(&time, &[0.0; 10]),
        "the signal is too short: 10 samples, at least 64 needed"
    );
    assert_eq!(
        message(&time, &[0.0; 9]),
        "time has 10 samples but the values have 9"
    );

    let mut time: Vec<f64> = (0..100).map(|i| i as f64 * 0.5).collect();
    time[40] = 19.0;
    assert_eq!(
        message(&time, &[0.0; 100]),
        "time is not strictly increasing at sample 40: 19.5 s then 19 s"
    );
    time[40] = 20.25;
    assert_eq!(
        message(&time, &[0.0; 100]),
        "time is not uniformly sampled at sample 40: step 0.75 s, expected 0.5 s"
    );
    let time: Vec<f64> = (0..100).map(|i| i as f64 * 0.5).collect();
    let mut v = vec![0.0; 100];
    v[7] = f64::NAN;
    assert_eq!(message(&time, &v), "sample 7 is not a finite number");

    // Pure noise: no carrier stands out.
    let history = AngleHistory::from_speed(&[0.0, 1.0], &[0.0, 0.0]).unwrap();
    let noise = probe_signal(
        &history,
        &ProbeOptions {
            noise: 1.0,
            ..ProbeOptions::new(TEETH, 10_000.0)
        },
    )
    .unwrap();
    let err = demodulate(&noise.time, &noise.voltage, &options).unwrap_err();
    assert!(matches!(err, SignalError::NoCarrier { .. }), "{err}");
    assert!(
        err.to_string()
            .starts_with("no carrier found: the strongest spectral peak is only "),
        "{err}"
    );

    // Order tracking needs increasing time and a positive speed.
    let err = AngleHistory::from_speed(&[0.0, 1.0, 1.0], &[1.0, 1.0, 1.0]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "time is not strictly increasing at sample 2: 1 s then 1 s"
    );
    let history =
        AngleHistory::from_speed(&[0.0, 1.0, 2.0, 3.0], &[10.0, -30.0, -30.0, 10.0]).unwrap();
    let err = order_track(&history, &OrderOptions::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the angle is not strictly increasing at sample 1 (the speed must stay positive)"
    );
    assert_eq!(
        AngleHistory::from_angle(&[], &[]).unwrap_err(),
        SignalError::Empty
    );
}

#[test]
fn cli_probe_ias_orders_round_trip() {
    // A simulation-like CSV at 1 kHz: 1500 -> 2100 rpm over 2 s with the 1 % order-2 ripple.
    let dir = std::env::temp_dir().join(format!("driveline-signal-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let w_ref = |t: f64| (1500.0 + 300.0 * t) * RPM;
    let f = |t: f64, theta: f64| w_ref(t) * (1.0 + RIPPLE * (2.0 * theta).sin());
    let (mut theta, dt) = (0.0, 1e-5);
    let mut text = String::from("time,flywheel.speed\n");
    for i in 0..=200_000 {
        let t = i as f64 * dt;
        if i % 100 == 0 {
            text.push_str(&format!("{},{}\n", t, f(t, theta)));
        }
        let k1 = f(t, theta);
        let k2 = f(t + 0.5 * dt, theta + 0.5 * dt * k1);
        let k3 = f(t + 0.5 * dt, theta + 0.5 * dt * k2);
        let k4 = f(t + dt, theta + dt * k3);
        theta += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    let path = |name: &str| dir.join(name).to_str().unwrap().to_string();
    std::fs::write(path("sim.csv"), text).unwrap();
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_driveline"))
            .args(args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    run(&[
        "probe",
        &path("sim.csv"),
        "--column",
        "flywheel.speed",
        "--teeth",
        "60",
        "--sample-rate",
        "40000",
        "--noise",
        "0.02",
        "--seed",
        "5",
        "--output",
        &path("probe.csv"),
    ]);
    run(&[
        "ias",
        &path("probe.csv"),
        "--teeth",
        "60",
        "--output",
        &path("ias.csv"),
    ]);
    let ias = std::fs::read_to_string(path("ias.csv")).unwrap();
    assert!(ias.starts_with("time,angle,speed,rpm\n"), "{}", &ias[..40]);
    let json = run(&[
        "orders",
        &path("ias.csv"),
        "--column",
        "speed",
        "--orders",
        "2,4",
        "--json",
    ]);
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    let rpm = value["rpm"].as_array().unwrap();
    let order2 = &value["orders"][0];
    assert_eq!(order2["order"], 2.0);
    assert!(rpm.len() >= 7, "{} blocks", rpm.len());
    for (r, a) in rpm.iter().zip(order2["amplitude"].as_array().unwrap()) {
        let expected = RIPPLE * r.as_f64().unwrap() * RPM;
        let error = a.as_f64().unwrap() / expected - 1.0;
        assert!(
            error.abs() < 0.01,
            "order-2 amplitude error {error} at {r} rpm"
        );
    }
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_driveline"))
        .args(["orders", &path("ias.csv"), "--column", "nope"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(
        String::from_utf8_lossy(&bad.stderr)
            .contains("no column 'nope' (columns: time, angle, speed, rpm)")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
