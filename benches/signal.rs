//! IAS demodulation of 10 million probe samples (a 50 s run-up at 200 kHz, 60 teeth).

use criterion::{Criterion, criterion_group, criterion_main};
use driveline::signal::{AngleHistory, IasOptions, ProbeOptions, demodulate, probe_signal};
use std::f64::consts::PI;
use std::hint::black_box;

fn ias_ten_million(c: &mut Criterion) {
    // Speed 1000 -> 3000 rpm over 50 s with a 1 % order-2 ripple, sampled every 1 ms.
    let rpm = 2.0 * PI / 60.0;
    let time: Vec<f64> = (0..=50_000).map(|i| i as f64 * 1e-3).collect();
    let mut angle = 0.0f64;
    let speed: Vec<f64> = time
        .iter()
        .map(|t| {
            let w = (1000.0 + 40.0 * t) * rpm * (1.0 + 0.01 * (2.0 * angle).sin());
            angle += w * 1e-3;
            w
        })
        .collect();
    let history = AngleHistory::from_speed(&time, &speed).unwrap();
    let options = ProbeOptions {
        noise: 0.05,
        seed: 1,
        ..ProbeOptions::new(60, 200_000.0)
    };
    let mut probe = probe_signal(&history, &options).unwrap();
    probe.time.truncate(10_000_000);
    probe.voltage.truncate(10_000_000);
    let ias_options = IasOptions::new(60);
    let mut group = c.benchmark_group("ias");
    group.sample_size(10);
    group.bench_function("demodulate_10M", |b| {
        b.iter(|| {
            demodulate(
                black_box(&probe.time),
                black_box(&probe.voltage),
                &ias_options,
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, ias_ten_million);
criterion_main!(benches);
