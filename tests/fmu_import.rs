//! The FMI 2 FMU packaged by the fmu-build library, unpacked, loaded with libloading and stepped
//! through the C ABI, against the native Simulator: bit-exact.

use driveline::model::Model;
use driveline::transient::{Simulator, SolverOptions};
use fmu_build::import::{Fmu2, guid};
use std::path::{Path, PathBuf};

/// The cdylib cargo built next to this test binary (the lib's crate types include cdylib).
fn cdylib() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    [
        deps.join("libdriveline.so"),
        deps.parent().unwrap().join("libdriveline.so"),
    ]
    .into_iter()
    .find(|p| p.exists())
    .expect("cargo builds libdriveline.so (crate-type cdylib) for the tests")
}

fn unpack(fmu: &Path, dir: &Path) {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    zip.extract(dir).unwrap();
}

#[test]
fn fmu_steps_like_the_native_simulator() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("driveline-fmu-import-{}", std::process::id()));
    let model_path = root.join("examples/compact_fwd_car.toml");
    let fmus = fmu_build::package(&model_path, &cdylib(), &out).unwrap();
    let dir = out.join("unpacked");
    unpack(&fmus[0], &dir);
    let model = Model::from_path(&model_path).unwrap();
    let table = fmu_build::variable_table(&model);
    let vr = |n: &str| table.by_name(n).unwrap().value_reference;
    let outputs: Vec<(u32, usize)> = model
        .outputs
        .iter()
        .map(|&n| {
            (
                vr(&format!(
                    "{}.{}",
                    model.nodes[n].name,
                    if model.nodes[n].kind == driveline::model::NodeKind::Rotation {
                        "speed"
                    } else {
                        "velocity"
                    }
                )),
                n,
            )
        })
        .collect();

    let mut fmu = Fmu2::instantiate(&dir, "Driveline", &guid(&dir).unwrap()).unwrap();
    let rpm = 1800.0;
    fmu.set_real(vr("initial_rpm"), rpm).unwrap();
    fmu.initialize().unwrap();

    let mut sim = Simulator::new(&model, SolverOptions::default()).unwrap();
    sim.initialize(rpm, 0.0).unwrap();
    let h = 1e-3;
    let mut worst: f64 = 0.0;
    for k in 0..500 {
        let t = k as f64 * h;
        let torque = if t < 0.1 {
            5.0
        } else {
            70.0 + 20.0 * (40.0 * t).sin()
        };
        fmu.set_real(vr("engine_torque"), torque).unwrap();
        fmu.do_step(t, h).unwrap();
        for _ in 0..10 {
            sim.step(torque).unwrap();
        }
        for &(r, n) in &outputs {
            worst = worst.max((fmu.get_real(r).unwrap() - sim.speed(n)).abs());
        }
    }
    assert_eq!(worst, 0.0, "FMU and native Simulator differ by {worst}");
    drop(fmu);
    std::fs::remove_dir_all(&out).ok();
}
