//! Linear model: pseudo-modal with every mode retained equals the full-coordinate integrator,
//! and both converge with order 2 as the step halves.

use driveline::model::Model;
use driveline::transient::{Simulator, SolverKind, SolverOptions};

const CHAIN: &str = r#"
format = "driveline-model/1"
name = "chain"
[[node]]
name = "engine"
inertia = 0.1
[[node]]
name = "hub"
inertia = 0.01
[[node]]
name = "load"
inertia = 0.5
[[element]]
type = "spring"
name = "k1"
nodes = ["engine", "hub"]
stiffness = 500.0
damping = 0.2
[[element]]
type = "spring"
name = "k2"
nodes = ["hub", "load"]
stiffness = 2000.0
damping = 0.5
"#;

/// Speeds of every node at the end of `duration` with a 10 N·m torque step at t = 0.
fn run(kind: SolverKind, step: f64, duration: f64) -> Vec<Vec<f64>> {
    let model = Model::from_toml_str(CHAIN, "chain.toml").unwrap();
    let options = SolverOptions {
        solver: kind,
        step,
        modes: None,
        max_frequency_hz: None,
        modal_damping: 0.05,
    };
    let mut sim = Simulator::new(&model, options).unwrap();
    sim.initialize(1000.0, 0.0).unwrap();
    let steps = (duration / step).round() as usize;
    let every = (steps / 100).max(1);
    let mut out = Vec::new();
    for k in 1..=steps {
        sim.step(10.0).unwrap();
        if k % every == 0 {
            out.push(sim.assembly().nodes().map(|d| sim.speed(d)).collect());
        }
    }
    out
}

#[test]
fn pseudo_modal_with_all_modes_equals_full() {
    let a = run(SolverKind::PseudoModal, 1e-4, 0.5);
    let b = run(SolverKind::Full, 1e-4, 0.5);
    let scale = b.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    eprintln!(
        "max |pseudo-modal - full| / max|speed| = {:.3e}",
        worst / scale
    );
    assert!(worst <= 1e-6 * scale, "{worst} vs {scale}");
}

#[test]
fn both_integrators_converge_with_order_two() {
    let duration = 0.2;
    for kind in [SolverKind::PseudoModal, SolverKind::Full] {
        let reference = run(kind, 1e-4 / 64.0, duration);
        let error = |step: f64| {
            let r = run(kind, step, duration);
            r.iter()
                .flatten()
                .zip(reference.iter().flatten())
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        };
        let (e1, e2, e3) = (error(4e-4), error(2e-4), error(1e-4));
        eprintln!(
            "{kind:?}: errors {e1:.3e} {e2:.3e} {e3:.3e}, ratios {:.3} {:.3}",
            e1 / e2,
            e2 / e3
        );
        // Second order: each halving divides the error by 4; the reference (step/64) adds a
        // relative bias below (1/64)^2 / (1/4)^2 = 0.4 %.
        for ratio in [e1 / e2, e2 / e3] {
            assert!((ratio - 4.0).abs() < 0.25, "{kind:?}: ratio {ratio}");
        }
    }
}
