//! Run-up of the paper's test rig (204 reduced DOFs): 1000 engine speeds x 3 orders at 6 nodes.

use criterion::{Criterion, criterion_group, criterion_main};
use driveline::assembly::Assembly;
use driveline::frequency::runup::{Runup, RunupSpec};
use driveline::frequency::{ForcedResponse, HarmonicOptions, Method};
use driveline::laws::Configuration;
use driveline::model::Model;
use faer::c64;
use std::hint::black_box;
use std::path::Path;

const SPEC: &str = r#"
format = "driveline-runup/1"
rpm_min = 300.0
rpm_max = 3000.0
count = 1000
outputs = ["flywheel", "pinion_45", "idle_4", "crown", "toothed_wheel", "wheel"]
modal_damping = 0.05
configuration = "clutch=drive2"
[excitation]
node = "flywheel"
orders = [ { order = 1.0, amplitude = 5.0 },
           { order = 2.0, amplitude = [[300.0, 20.0], [3000.0, 35.0]] },
           { order = 4.0, amplitude = 4.0 } ]
"#;

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/paper_test_rig.toml");
    let model = Model::from_path(&path).unwrap();
    let asm = Assembly::new(&model).unwrap();
    let spec = RunupSpec::from_toml_str(SPEC, "bench").unwrap();
    let mut runup = Runup::new(&asm, &spec).unwrap();
    c.bench_function("runup_rig_modal_sweep_1000x3", |b| {
        b.iter(|| black_box(runup.sweep().unwrap()))
    });
    let mut group = c.benchmark_group("slow");
    group.sample_size(10);
    group.bench_function("runup_rig_modal_setup_and_sweep_1000x3", |b| {
        b.iter(|| black_box(Runup::new(&asm, &spec).unwrap().sweep().unwrap()))
    });
    let cfg = Configuration::parse(&asm, "clutch=drive2").unwrap();
    let options = HarmonicOptions {
        modal_damping: 0.05,
        method: Method::Direct,
        modes: None,
    };
    let mut direct =
        ForcedResponse::new(&asm, &cfg, &options, &[(asm.input, 1.0)], &[asm.input]).unwrap();
    let mut out = [c64::new(0.0, 0.0)];
    group.bench_function("direct_rig_one_frequency", |b| {
        b.iter(|| {
            direct.solve(black_box(33.0), &mut out).unwrap();
            black_box(out[0])
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
