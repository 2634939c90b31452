//! 10 s of simulated time of the surging tip-in (scenario (a)) at a 1e-4 s step: pseudo-modal
//! with the default basis (the modes up to 1000 Hz and the static-correction modes of the
//! closed contacts), with 20 modes, and the full-coordinate solver, measured in one run. Each sample includes the
//! assembly, the quasi-static initial state and the first entry (eigen solution) of every
//! configuration; the `steps_only` variants time the 100 000 steps of a simulator that was
//! set up and initialized outside the measurement (bases of later configurations are still
//! built on first entry inside it).
//!
//! Cost of a pseudo-modal step here (callgrind, ~8 000 instructions, ~1.3 us on the 2-core
//! machine; d = 20 modes, p = 6 smooth forces, 7 switching couplings): Newton on the smooth
//! forces ~3 000 (2.7 evaluations of 6 arctangents and of `E g`, 1.7 reduced solves: the clutch
//! sits in the sticking band of its smoothed friction, so its force changes every step),
//! crossing measures ~1 500, `S^-1 r` ~900, `B^T v` and `S^-1 B g` ~650, O(d) updates ~400,
//! crossing-step operators ~250 on average. The damping `Phi^T C Phi` of the element dampers is
//! full, so the step is not a per-mode recurrence; ~1 100 floating-point operations a step in
//! baseline x86-64 (SSE2, no FMA) code put 100 ns a step out of reach.
//!
//! `transient_1s_near_standstill`: 1 s (10 000 steps, pseudo-modal, the default basis) of the compact
//! car driving steadily (2000 rpm, 60 N·m), at rest (0 rpm, 0 N·m: the clutch held, every mesh
//! unloaded at its flank) and creeping to rest (30 rpm, 0 N·m: the smoothed drags and rolling
//! resistance near zero speed), each after a first second that builds its bases; target: near
//! standstill at most 2x the driving run.
//!
//! `transient_1s_chain_1000_nodes`: the CLI's run (`transient::run`: steps, peak torques,
//! recording every 1 ms) of 1 s at a 1e-4 s step, pseudo-modal with 20 modes, of a chain of
//! 1000 nodes and 999 damped shafts driven by a torque ramp; target: under 5 s. Its cost
//! grows linearly with the nodes: the basis (all modes of the tridiagonal chain, O(n²) once)
//! and per step O(n d) for the outputs of every element.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use driveline::model::Model;
use driveline::transient::{self, Scenario, Simulator, SolverKind, SolverOptions};
use std::hint::black_box;
use std::path::PathBuf;

fn prepared(model: &Model, scenario: &Scenario, options: &SolverOptions) -> Simulator {
    let mut sim = Simulator::new(model, options.clone()).unwrap();
    sim.initialize(scenario.initial_rpm, scenario.excitation.mean_at(0.0))
        .unwrap();
    sim
}

fn simulate(model: &Model, scenario: &Scenario, options: &SolverOptions) -> f64 {
    steps(prepared(model, scenario, options), scenario)
}

fn steps(mut sim: Simulator, scenario: &Scenario) -> f64 {
    let ex = &scenario.excitation;
    let input = sim.assembly().input_node();
    for _ in 0..100_000 {
        let t = ex.torque(sim.time(), sim.angle(input), sim.speed(input));
        sim.step(t).unwrap();
    }
    sim.speed(input)
}

fn bench(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    let scenario = Scenario::from_path(&dir.join("surging_tip_in.toml")).unwrap();
    let model = scenario
        .apply_to(&Model::from_path(&dir.join("compact_fwd_car.toml")).unwrap())
        .unwrap();
    let mut group = c.benchmark_group("transient_10s_surging_tip_in");
    group.sample_size(10);
    let default = SolverOptions::default().max_frequency_hz;
    for (name, solver, modes, max_frequency_hz) in [
        (
            "pseudo_modal_default",
            SolverKind::PseudoModal,
            None,
            default,
        ),
        (
            "pseudo_modal_20_modes",
            SolverKind::PseudoModal,
            Some(20),
            None,
        ),
        ("full", SolverKind::Full, None, None),
    ] {
        let options = SolverOptions {
            solver,
            step: 1e-4,
            modes,
            max_frequency_hz,
            ..SolverOptions::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| black_box(simulate(&model, &scenario, &options)))
        });
        group.bench_function(format!("{name}_steps_only"), |b| {
            b.iter_batched(
                || prepared(&model, &scenario, &options),
                |sim| black_box(steps(sim, &scenario)),
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();

    let car = Model::from_path(&dir.join("compact_fwd_car.toml")).unwrap();
    let mut group = c.benchmark_group("transient_1s_near_standstill");
    group.sample_size(10);
    for (name, rpm, torque) in [
        ("driving_2000_rpm_60_nm", 2000.0, 60.0),
        ("at_rest", 0.0, 0.0),
        ("creeping_from_30_rpm", 30.0, 0.0),
    ] {
        let settled = || {
            let mut sim = Simulator::new(&car, SolverOptions::default()).unwrap();
            sim.initialize(rpm, torque).unwrap();
            for _ in 0..10_000 {
                sim.step(torque).unwrap();
            }
            sim
        };
        group.bench_function(name, |b| {
            b.iter_batched(
                settled,
                |mut sim| {
                    for _ in 0..10_000 {
                        sim.step(torque).unwrap();
                    }
                    black_box(sim.speed(sim.assembly().input_node()))
                },
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();

    let (chain, scenario) = chain_1000_nodes();
    let mut group = c.benchmark_group("transient_1s_chain_1000_nodes");
    group.sample_size(10);
    group.bench_function("pseudo_modal_20_modes", |b| {
        b.iter(|| {
            let out = transient::run(&chain, &scenario, scenario.solver_options(), &mut |_| {});
            black_box(out.unwrap().recording.rows.len())
        })
    });
    group.finish();
}

/// A chain of 1000 nodes (0.01 kg·m², the ends 0.1) and 999 shafts (1e6 N·m/rad, 0.5
/// N·m·s/rad) from `n0`, and 1 s of it from 1000 rpm under a torque ramp of 10 to 50 N·m
/// over 10 ms.
fn chain_1000_nodes() -> (Model, Scenario) {
    let n = 1000;
    let mut text =
        String::from("format = \"driveline-model/1\"\nname = \"chain\"\ninput = \"n0\"\n");
    for i in 0..n {
        let inertia = if i == 0 || i == n - 1 { 0.1 } else { 0.01 };
        text += &format!("[[node]]\nname = \"n{i}\"\ninertia = {inertia}\n");
    }
    for i in 0..n - 1 {
        text += &format!(
            "[[element]]\ntype = \"shaft\"\nname = \"s{i}\"\nnodes = [\"n{i}\", \"n{}\"]\nstiffness = 1.0e6\ndamping = 0.5\ninertia = 0.0\n",
            i + 1
        );
    }
    let model = Model::from_toml_str(&text, "chain").unwrap();
    let scenario = Scenario::from_toml_str(
        "format = \"driveline-scenario/1\"\nduration = 1.0\nstep = 1.0e-4\noutput_interval = 1.0e-3\ninitial_rpm = 1000.0\nsolver = \"pseudo-modal\"\nmodes = 20\n[excitation]\nnode = \"n0\"\nmean_torque = [[0.0, 10.0], [0.01, 50.0]]\n",
        "chain scenario",
        None,
    )
    .unwrap();
    (scenario.apply_to(&model).unwrap(), scenario)
}

criterion_group!(benches, bench);
criterion_main!(benches);
