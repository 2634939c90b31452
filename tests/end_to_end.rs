//! End to end (issue 5): a transient run-up at slowly rising speed on a linear driveline, its
//! flywheel speed turned into a 60-tooth probe signal, demodulated (Hilbert) and order-tracked,
//! agrees with the linearized harmonic run-up prediction away from the resonance peak.

mod common;

use driveline::assembly::Assembly;
use driveline::frequency::{HarmonicOptions, Method, harmonic};
use driveline::laws::Configuration;
use driveline::signal::{
    AngleHistory, IasOptions, OrderOptions, ProbeOptions, demodulate, order_track, probe_signal,
};
use driveline::transient::{Simulator, SolverKind, SolverOptions};
use std::f64::consts::PI;

/// Flywheel - linear clutch spring - gearbox - soft shaft - large load inertia: modes at about
/// 8 Hz and 62 Hz, the second crossed by order 2 at about 1850 rpm.
const MODEL: &str = r#"format = "driveline-model/1"
name = "linear_runup"
[[node]]
name = "flywheel"
inertia = 0.15
[[node]]
name = "gearbox"
inertia = 0.01
[[node]]
name = "load"
inertia = 20.0
[[element]]
type = "spring"
name = "clutch"
nodes = ["flywheel", "gearbox"]
stiffness = 400.0
[[element]]
type = "spring"
name = "shaft"
nodes = ["gearbox", "load"]
stiffness = 1500.0
"#;

#[test]
fn transient_runup_through_probe_ias_and_orders_matches_the_harmonic_prediction() {
    let model = common::model(MODEL);
    let zeta = 0.05;
    let (order, amplitude) = (2.0, 20.0);
    let (rpm0, rpm1, duration) = (1200.0, 2400.0, 20.0);
    // Uniform acceleration of the whole line from rpm0 to rpm1.
    let total_inertia = 0.15 + 0.01 + 20.0;
    let mean_torque = total_inertia * (rpm1 - rpm0) * PI / 30.0 / duration;

    let options = SolverOptions {
        solver: SolverKind::PseudoModal,
        step: 1e-4,
        modes: None,
        max_frequency_hz: None,
        modal_damping: zeta,
    };
    let mut sim = Simulator::new(&model, options).unwrap();
    sim.initialize(rpm0, mean_torque).unwrap();
    let input = sim.assembly().input;
    let steps = (duration / 1e-4) as usize;
    let (mut time, mut speed) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    for _ in 0..steps {
        time.push(sim.time());
        speed.push(sim.speed(input));
        let torque = mean_torque + amplitude * (order * sim.angle(input)).sin();
        sim.step(torque).unwrap();
    }

    // The measurement chain: probe -> IAS -> order tracking.
    let history = AngleHistory::from_speed(&time, &speed).unwrap();
    let probe = probe_signal(&history, &ProbeOptions::new(60, 50_000.0)).unwrap();
    let ias = demodulate(&probe.time, &probe.voltage, &IasOptions::new(60)).unwrap();
    let demodulated = AngleHistory::from_speed(&ias.time, &ias.speed).unwrap();
    let orders = OrderOptions {
        orders: vec![order],
        ..OrderOptions::default()
    };
    let spectrum = order_track(&demodulated, &orders).unwrap();
    assert!(
        spectrum.blocks.len() > 50,
        "{} blocks",
        spectrum.blocks.len()
    );

    // The prediction: linearized response at the block's mean speed.
    let asm = Assembly::new(&model).unwrap();
    let cfg = Configuration::default_for(&asm);
    let modes = driveline::modal::solve(&asm, &cfg, None).unwrap();
    let f2 = modes.frequencies_hz()[2];
    let critical = 60.0 * f2 / order;
    assert!(
        (1500.0..2200.0).contains(&critical),
        "critical speed {critical}"
    );
    let rpm: Vec<f64> = spectrum.blocks.iter().map(|b| b.rpm).collect();
    let frequencies: Vec<f64> = rpm.iter().map(|r| order * r / 60.0).collect();
    let hopts = HarmonicOptions {
        modal_damping: zeta,
        method: Method::Modal,
        modes: None,
    };
    let predicted = harmonic(&asm, &cfg, &hopts, input, amplitude, &frequencies).unwrap();

    let (mut compared, mut worst) = (0, 0.0f64);
    for (k, block) in spectrum.blocks.iter().enumerate() {
        // Away from the peak (half-power band ~ +-zeta) and from the ends of the record.
        if (block.rpm / critical - 1.0).abs() < 0.15
            || block.rpm < rpm0 + 30.0
            || block.rpm > rpm1 - 30.0
        {
            continue;
        }
        let measured = block.amplitudes[0];
        let expected = predicted.speed_amplitude[input][k];
        let error = (measured / expected - 1.0).abs();
        worst = worst.max(error);
        compared += 1;
        assert!(
            error < 0.05,
            "at {:.0} rpm: measured {measured:.5} rad/s, predicted {expected:.5} rad/s",
            block.rpm
        );
    }
    assert!(compared > 20, "only {compared} blocks compared");
    // The measured peak sits at the critical speed (within the 8-revolution block spacing).
    let peak = spectrum
        .blocks
        .iter()
        .max_by(|a, b| a.amplitudes[0].total_cmp(&b.amplitudes[0]))
        .unwrap();
    assert!(
        (peak.rpm / critical - 1.0).abs() < 0.02,
        "peak at {} rpm, critical {critical}",
        peak.rpm
    );
    eprintln!("compared {compared} blocks, worst relative difference {worst:.4}");
}
