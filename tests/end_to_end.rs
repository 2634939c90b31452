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
    let input = sim.assembly().input_node();
    let nodes = [input, sim.assembly().node("gearbox").unwrap()];
    let steps = (duration / 1e-4) as usize;
    let mut time = Vec::with_capacity(steps);
    let mut speed = vec![Vec::with_capacity(steps); nodes.len()];
    for _ in 0..steps {
        time.push(sim.time());
        for (s, &n) in speed.iter_mut().zip(&nodes) {
            s.push(sim.speed(n));
        }
        let torque = mean_torque + amplitude * (order * sim.angle(input)).sin();
        sim.step(torque).unwrap();
    }

    // The measurement chain for each node: probe -> IAS -> order tracking.
    let orders = OrderOptions {
        orders: vec![order],
        ..OrderOptions::default()
    };
    let spectra: Vec<_> = speed
        .iter()
        .map(|s| {
            let history = AngleHistory::from_speed(&time, s).unwrap();
            let probe = probe_signal(&history, &ProbeOptions::new(60, 50_000.0)).unwrap();
            let ias = demodulate(&probe.time, &probe.voltage, &IasOptions::new(60)).unwrap();
            let demodulated = AngleHistory::from_speed(&ias.time, &ias.speed).unwrap();
            order_track(&demodulated, &orders).unwrap()
        })
        .collect();
    assert!(
        spectra[0].blocks.len() > 50,
        "{} blocks",
        spectra[0].blocks.len()
    );

    // The prediction: linearized response at each block's mean speed.
    let asm = Assembly::new(&model).unwrap();
    let cfg = Configuration::default_for(&asm);
    let modes = driveline::modal::solve(&asm, &cfg, None).unwrap();
    let critical = 60.0 * modes.frequencies_hz()[2] / order;
    assert!(
        (1500.0..2200.0).contains(&critical),
        "critical speed {critical}"
    );
    let hopts = HarmonicOptions {
        modal_damping: zeta,
        method: Method::Modal,
        modes: None,
    };
    let (mut compared, mut worst) = (0, 0.0f64);
    for (spectrum, &node) in spectra.iter().zip(&nodes) {
        let frequencies: Vec<f64> = spectrum
            .blocks
            .iter()
            .map(|b| order * b.rpm / 60.0)
            .collect();
        let predicted =
            harmonic(&asm, &cfg, &hopts, input.index(), amplitude, &frequencies).unwrap();
        for (k, block) in spectrum.blocks.iter().enumerate() {
            // Away from the peak (half-power band ~ +-zeta) and from the ends of the record.
            let near_peak = (block.rpm / critical - 1.0).abs() < 0.15;
            if near_peak || block.rpm < rpm0 + 30.0 || block.rpm > rpm1 - 30.0 {
                continue;
            }
            let measured = block.amplitudes[0];
            let expected = predicted.speed_amplitude[node.index()][k];
            let error = (measured / expected - 1.0).abs();
            worst = worst.max(error);
            compared += 1;
            assert!(
                error < 0.05,
                "node {} at {:.0} rpm: measured {measured:.5} rad/s, predicted {expected:.5}",
                node.index(),
                block.rpm
            );
        }
    }
    assert!(compared > 40, "only {compared} blocks compared");
    // The gearbox's measured peak sits at the critical speed (within the block spacing).
    let peak = spectra[1]
        .blocks
        .iter()
        .max_by(|a, b| a.amplitudes[0].total_cmp(&b.amplitudes[0]))
        .unwrap();
    assert!(
        (peak.rpm / critical - 1.0).abs() < 0.02,
        "peak at {} rpm, critical {critical}",
        peak.rpm
    );
    eprintln!("compared {compared} blocks, worst relative difference {worst:.2e}");
}
