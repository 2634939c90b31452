//! Many smooth forces in one step: a shaft chain with a constant drag to ground on each of its
//! ten nodes (ten smooth forces, beyond the sizes the step's Newton solver unrolls exactly, so
//! the padded solver runs). The drags are saturated at these speeds, so the chain's angular
//! momentum falls at the sum of the drag torques; pseudo-modal (every mode) and full agree. A
//! model with more smooth forces than a step carries is rejected by name.

use driveline::model::Model;
use driveline::transient::{Simulator, SolverKind, SolverOptions};

const NODES: usize = 10;
const INERTIA: f64 = 0.05;
/// Drag of node `i`: `0.1 (i + 1)` N·m, smoothing 100 s/rad.
const SMOOTHING: f64 = 100.0;

fn chain(nodes: usize) -> String {
    let mut t = String::from("format = \"driveline-model/1\"\nname = \"dragged_chain\"\n");
    for i in 0..nodes {
        t += &format!("[[node]]\nname = \"n{i}\"\ninertia = {INERTIA}\n");
    }
    for i in 1..nodes {
        t += &format!(
            "[[element]]\ntype = \"spring\"\nname = \"k{i}\"\nnodes = [\"n{}\", \"n{i}\"]\n\
             stiffness = 1000.0\ndamping = 0.1\n",
            i - 1
        );
    }
    for i in 0..nodes {
        t += &format!(
            "[[element]]\ntype = \"drag\"\nname = \"drag{i}\"\nnodes = [\"n{i}\"]\n\
             constant = {}\nsmoothing = {SMOOTHING}\n",
            0.1 * (i + 1) as f64
        );
    }
    t
}

/// Node speeds at the start and after `steps` steps of 1e-4 s without engine torque.
fn run(kind: SolverKind, steps: usize) -> (Vec<f64>, Vec<f64>) {
    let model = Model::from_toml_str(&chain(NODES), "dragged_chain.toml").unwrap();
    let options = SolverOptions {
        solver: kind,
        step: 1e-4,
        modes: None,
        max_frequency_hz: None,
        ..SolverOptions::default()
    };
    let mut sim = Simulator::new(&model, options).unwrap();
    sim.initialize(2000.0, 0.0).unwrap();
    let start = sim.assembly().nodes().map(|i| sim.speed(i)).collect();
    for _ in 0..steps {
        sim.step(0.0).unwrap();
    }
    (
        start,
        sim.assembly().nodes().map(|i| sim.speed(i)).collect(),
    )
}

#[test]
fn ten_saturated_drags_take_the_momentum_at_their_sum() {
    let steps = 10_000;
    let t = steps as f64 * 1e-4;
    let total_drag: f64 = (0..NODES).map(|i| 0.1 * (i + 1) as f64).sum();
    let (start, end) = run(SolverKind::PseudoModal, steps);
    let drop = INERTIA * (start.iter().sum::<f64>() - end.iter().sum::<f64>());
    // Springs and modal damping exchange momentum only inside the chain. At ~200 rad/s the
    // smoothed drags are (2/pi) atan(s w) = 1 - 2/(pi s w) of their constant (3.1e-5 less),
    // taken at each node's mean speed: what that leaves out, the curvature of 1/w over the
    // 5 % speed change (3.1e-5 x 0.05^2 / 12 ~ 7e-9) and the next term of the series, stays
    // below the bound of 1e-7.
    let constant = total_drag * t;
    let expected: f64 = (0..NODES)
        .map(|i| {
            let mean = 0.5 * (start[i] + end[i]);
            0.1 * (i + 1) as f64 * t * (1.0 - 2.0 / (std::f64::consts::PI * SMOOTHING * mean))
        })
        .sum();
    eprintln!(
        "momentum drop {drop:.9} N·m·s; constant drags {constant:.9} ({:.2e}), saturation \
         included {expected:.9} ({:.2e})",
        drop / constant - 1.0,
        drop / expected - 1.0
    );
    assert!((drop / expected - 1.0).abs() < 1e-7, "{drop} vs {expected}");
    assert!(end.iter().all(|w| *w > 150.0), "the drags stay saturated");
    let (_, full) = run(SolverKind::Full, steps);
    for (a, b) in end.iter().zip(&full) {
        assert!(
            (a - b).abs() <= 1e-6 * b.abs(),
            "pseudo-modal {a} vs full {b}"
        );
    }
}

#[test]
fn more_smooth_forces_than_a_step_carries_are_rejected_by_name() {
    let model = Model::from_toml_str(&chain(65), "dragged_chain.toml").unwrap();
    let err = Simulator::new(&model, SolverOptions::default()).unwrap_err();
    let text = err.to_string();
    assert_eq!(
        text,
        "the model has 65 smooth forces (clutch frictions, constant drags, road loads); a \
         transient step carries at most 64",
    );
}
