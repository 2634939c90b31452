//! Cost of the engine model: one evaluation of the crank torque (four cylinders: pressure,
//! travel, gas, inertia and friction torques and their derivatives), as the transient calls it
//! inside each internal step, and the operating point of a new throttle; and the car's
//! engine-driven tip-in (examples/engine_tip_in.toml, its first second) against the same
//! tip-in under a table of the engine's cycle-mean torque.

use criterion::{Criterion, criterion_group, criterion_main};
use driveline::engine::Engine;
use driveline::io::EngineFile;
use driveline::model::Model;
use driveline::transient::{self, Scenario, Schedule};
use std::hint::black_box;
use std::path::Path;

fn engine(c: &mut Criterion) {
    let engine = Engine::new(EngineFile::default_engine());
    let point = engine.operating_point(0.8, true);
    // A crank angle that advances as at 3000 rpm with a step of 1e-4 s.
    let advance = 3000.0 * std::f64::consts::PI / 30.0 * 1e-4;
    let mut theta = 0.0;
    c.bench_function("engine torque, one evaluation (4 cylinders)", |b| {
        b.iter(|| {
            theta += advance;
            black_box(engine.torque(&point, black_box(theta), 314.0))
        })
    });
    c.bench_function("engine operating point of a throttle", |b| {
        b.iter(|| black_box(engine.operating_point(black_box(0.37), true)))
    });
    c.bench_function("engine precomputation (Engine::new)", |b| {
        b.iter(|| black_box(Engine::new(EngineFile::default_engine())))
    });
}

fn tip_in(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scenario = Scenario::from_path(&root.join("examples/engine_tip_in.toml")).unwrap();
    scenario.duration = 1.0;
    let model = Model::from_path(scenario.model.as_ref().unwrap()).unwrap();
    let model = scenario.apply_to(&model).unwrap();
    // The same tip-in under the engine's cycle-mean torque at 2000 rpm, as a table.
    let drive = scenario.excitation.engine.clone().unwrap();
    let speed = 2000.0 * std::f64::consts::PI / 30.0;
    let table = match &drive.throttle {
        Schedule::Table(rows) => rows
            .iter()
            .map(|&(t, _)| (t, drive.mean_torque(t, speed)))
            .collect(),
        Schedule::Constant(_) => unreachable!("the example opens the throttle"),
    };
    let mut tabled = scenario.clone();
    tabled.excitation.engine = None;
    tabled.excitation.mean = Schedule::Table(table);
    let mut group = c.benchmark_group("tip-in 1 s, default basis");
    group.sample_size(10);
    for (name, s) in [("engine model", &scenario), ("torque table", &tabled)] {
        group.bench_function(name, |b| {
            b.iter(|| transient::run(&model, s, s.solver_options(), &mut |_| {}).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, engine, tip_in);
criterion_main!(benches);
