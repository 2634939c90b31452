//! Modal analysis: all modes of a 200-DOF chain (tridiagonal solver, and the dense one for
//! comparison), the lowest 20 of a 2000-DOF chain, the lowest 10 of a 10 000-DOF chain, and
//! the paper's test rig. Run with `cargo bench --bench modal`.

use criterion::{Criterion, criterion_group, criterion_main};
use driveline::assembly::Assembly;
use driveline::laws::{Configuration, LinearSystem};
use driveline::modal;
use driveline::model::Model;
use std::hint::black_box;

fn chain(dofs: usize) -> Model {
    let text = format!(
        "format = \"driveline-model/1\"\nname = \"chain\"\n[[node]]\nname = \"left\"\ninertia = 0.1\n[[node]]\nname = \"right\"\ninertia = 1.0\n[[element]]\ntype = \"shaft\"\nname = \"rod\"\nnodes = [\"left\", \"right\"]\nstiffness = 1.0e4\ninertia = 0.5\nsegments = {}\n",
        dofs - 1
    );
    Model::from_toml_str(&text, "chain").expect("valid chain")
}

fn bench(c: &mut Criterion) {
    let cases = [
        ("chain 200 DOFs, all modes", chain(200), None),
        ("chain 2000 DOFs, lowest 20", chain(2000), Some(20)),
        (
            "paper test rig, all modes",
            Model::from_path(std::path::Path::new("examples/paper_test_rig.toml")).expect("rig"),
            None,
        ),
    ];
    for (name, model, count) in cases {
        let asm = Assembly::new(&model).expect("assembles");
        let cfg = Configuration::default_for(&asm);
        c.bench_function(&format!("modal: {name} ({} DOFs)", asm.reduced_dim), |b| {
            b.iter(|| modal::solve(black_box(&asm), &cfg, count).expect("modes"))
        });
    }
    // Large enough that an O(n²) step would show: ten samples.
    let asm = Assembly::new(&chain(10_000)).expect("assembles");
    let cfg = Configuration::default_for(&asm);
    let mut group = c.benchmark_group("modal: large chain");
    group.sample_size(10);
    group.bench_function("chain 10000 DOFs, lowest 10", |b| {
        b.iter(|| modal::solve(black_box(&asm), &cfg, Some(10)).expect("modes"))
    });
    group.finish();
    let asm = Assembly::new(&chain(200)).expect("assembles");
    let cfg = Configuration::default_for(&asm);
    c.bench_function("modal: chain 200 DOFs, all modes, dense solver", |b| {
        b.iter(|| {
            let system = LinearSystem::new(black_box(&asm), &cfg);
            modal::solve_system_with(&asm, &system, None, modal::Method::Dense).expect("modes")
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
