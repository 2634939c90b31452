//! The FMI 2 FMU packaged by the fmu-build library, unpacked, loaded with libloading and stepped
//! through the C ABI, against the native Simulator: bit-exact.

mod common;

use common::cdylib;
use driveline::model::Model;
use driveline::transient::{Simulator, SolverOptions};
use fmu_build::import::{Fmu2, guid};
use std::path::Path;

fn unpack(fmu: &Path, dir: &Path) {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    zip.extract(dir).unwrap();
}

#[test]
fn fmu_steps_like_the_native_simulator() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let out = std::env::temp_dir().join(format!("driveline-fmu-import-{}", std::process::id()));
    let model_path = root.join("examples/compact_fwd_car.toml");
    let fmus = fmu_build::package(
        &fmu_build::Source::read(&model_path, None).unwrap(),
        &cdylib(),
        &out,
    )
    .unwrap();
    let dir = out.join("unpacked");
    unpack(&fmus[0], &dir);
    let model = Model::from_path(&model_path).unwrap();
    let table = fmu_build::variable_table(&model, false);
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
    let outputs: Vec<_> = outputs
        .into_iter()
        .map(|(r, n)| (r, sim.assembly().node(&model.nodes[n].name).unwrap()))
        .collect();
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

/// The driveline packed with the engine model (`DrivelineEngine.fmu`, resources/engine.toml)
/// loads its engine from the resources and steps as a slave built with the same engine, bit
/// for bit, through throttle changes; a model naming an engine file that is not there is
/// refused at packaging, naming the file.
#[test]
fn the_fmu_with_the_engine_inside_steps_like_the_slave() {
    use driveline::engine::Engine;
    use driveline::fmi::slave::Slave;
    use driveline::fmi::unit::Unit;
    use driveline::fmi::variables::VarType;
    use driveline::io::EngineFile;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let out = std::env::temp_dir().join(format!("driveline-fmu-engine-{}", std::process::id()));
    let model_path = root.join("examples/compact_fwd_car.toml");
    let engine_path = root.join("examples/engine_inline_four.toml");
    let source = fmu_build::Source::read(&model_path, Some(&engine_path)).unwrap();
    let fmus = fmu_build::package(&source, &cdylib(), &out).unwrap();
    assert!(fmus[0].ends_with("fmi2/DrivelineEngine.fmu"), "{fmus:?}");
    let dir = out.join("unpacked");
    unpack(&fmus[0], &dir);
    assert!(dir.join("resources/engine.toml").is_file());

    let engine = Engine::new(EngineFile::from_path(&engine_path).unwrap());
    let mut slave = Slave::with_engine(Model::from_path(&model_path).unwrap(), Some(engine));
    let vr = |n: &str| slave.table().by_name(n).unwrap().value_reference;
    let (rpm, throttle, speed) = (vr("initial_rpm"), vr("throttle"), vr("flywheel.speed"));
    let mut fmu = Fmu2::instantiate(&dir, "Driveline", &guid(&dir).unwrap()).unwrap();
    fmu.set_real(rpm, 2000.0).unwrap();
    fmu.set_real(throttle, 0.1).unwrap();
    fmu.initialize().unwrap();
    slave
        .set(&[rpm, throttle], &[2000.0, 0.1], VarType::Real)
        .unwrap();
    slave.exit_initialization().unwrap();
    let h = 1e-3;
    let mut native = [0.0];
    for k in 0..300 {
        let t = k as f64 * h;
        let x = if t < 0.1 { 0.1 } else { 0.8 };
        fmu.set_real(throttle, x).unwrap();
        slave.set(&[throttle], &[x], VarType::Real).unwrap();
        fmu.do_step(t, h).unwrap();
        slave.do_step(t, h).unwrap();
        slave.get(&[speed], &mut native, VarType::Real).unwrap();
        let packed = fmu.get_real(speed).unwrap();
        assert_eq!(
            packed.to_bits(),
            native[0].to_bits(),
            "t = {t}: {packed} vs {}",
            native[0]
        );
    }
    drop(fmu);

    let dangling = out.join("dangling.toml");
    std::fs::write(
        &dangling,
        driveline::model::DEFAULT_MODEL_TOML.replace(
            "name = \"compact_fwd_car\"",
            "name = \"compact_fwd_car\"\nengine = \"no_such_engine.toml\"",
        ),
    )
    .unwrap();
    let e = fmu_build::Source::read(&dangling, None)
        .err()
        .expect("a missing engine file is refused")
        .to_string();
    assert!(e.contains("no_such_engine.toml"), "{e}");
    std::fs::remove_dir_all(&out).ok();
}

/// `Engine.fmu` (the same library named `Engine`, resources/engine.toml alone) instantiates the
/// engine unit: its torque through the C ABI is the engine model's at the inputs, bit for bit,
/// and its time advances with the steps.
#[test]
fn the_engine_fmu_answers_through_the_c_abi() {
    use driveline::engine::Engine;
    use driveline::io::EngineFile;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let out = std::env::temp_dir().join(format!("driveline-engine-fmu-{}", std::process::id()));
    let engine_path = root.join("examples/engine_inline_four.toml");
    let source = fmu_build::EngineSource::read(&engine_path).unwrap();
    let table = source.interface().table;
    let fmus = fmu_build::package_engine(&source, &cdylib(), &out).unwrap();
    assert!(fmus[0].ends_with("fmi2/Engine.fmu"), "{fmus:?}");
    let dir = out.join("unpacked");
    unpack(&fmus[0], &dir);
    assert!(dir.join("binaries/linux64/Engine.so").is_file());
    let vr = |n: &str| table.by_name(n).unwrap().value_reference;
    let mut fmu = Fmu2::instantiate(&dir, "Engine", &guid(&dir).unwrap()).unwrap();
    fmu.initialize().unwrap();
    let engine = Engine::new(EngineFile::from_path(&engine_path).unwrap());
    let point = engine.operating_point(0.7, true);
    fmu.set_real(vr("throttle"), 0.7).unwrap();
    for k in 0..50 {
        let (angle, speed) = (0.37 * k as f64, 150.0 + k as f64);
        fmu.set_real(vr("crank_angle"), angle).unwrap();
        fmu.set_real(vr("speed"), speed).unwrap();
        let torque = fmu.get_real(vr("torque")).unwrap();
        assert_eq!(
            torque.to_bits(),
            engine.torque(&point, angle, speed).total.to_bits()
        );
        fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    assert!((fmu.get_real(vr("time")).unwrap() - 0.05).abs() < 1e-12);
    drop(fmu);
    std::fs::remove_dir_all(&out).ok();
}
