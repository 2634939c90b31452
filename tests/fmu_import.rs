//! The FMI 2 FMU packaged by the fmu-build library, unpacked, loaded with libloading and stepped
//! through the C ABI, against the native Simulator: bit-exact.

use driveline::model::Model;
use driveline::transient::{Simulator, SolverOptions};
use std::ffi::{CString, c_char, c_int, c_uint, c_void};
use std::path::{Path, PathBuf};

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Callbacks,
    c_int,
    c_int,
) -> *mut c_void;
type Simple = unsafe extern "C" fn(*mut c_void) -> c_int;
type Setup = unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int;
type GetReal = unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *mut f64) -> c_int;
type SetReal = unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *const f64) -> c_int;
type DoStep = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
type Free = unsafe extern "C" fn(*mut c_void);

#[repr(C)]
struct Callbacks {
    logger: *const c_void,
    allocate: *const c_void,
    free: *const c_void,
    step_finished: *const c_void,
    env: *mut c_void,
}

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
    let md = std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap();
    let guid = md
        .split("guid=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .to_string();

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

    // SAFETY: loading our own library; the symbols have the FMI 2 signatures declared above.
    unsafe {
        let lib = libloading::Library::new(dir.join("binaries/linux64/Driveline.so")).unwrap();
        let instantiate: libloading::Symbol<Instantiate> = lib.get(b"fmi2Instantiate").unwrap();
        let setup: libloading::Symbol<Setup> = lib.get(b"fmi2SetupExperiment").unwrap();
        let enter: libloading::Symbol<Simple> = lib.get(b"fmi2EnterInitializationMode").unwrap();
        let exit: libloading::Symbol<Simple> = lib.get(b"fmi2ExitInitializationMode").unwrap();
        let get: libloading::Symbol<GetReal> = lib.get(b"fmi2GetReal").unwrap();
        let set: libloading::Symbol<SetReal> = lib.get(b"fmi2SetReal").unwrap();
        let do_step: libloading::Symbol<DoStep> = lib.get(b"fmi2DoStep").unwrap();
        let free: libloading::Symbol<Free> = lib.get(b"fmi2FreeInstance").unwrap();
        let cb = Callbacks {
            logger: std::ptr::null(),
            allocate: std::ptr::null(),
            free: std::ptr::null(),
            step_finished: std::ptr::null(),
            env: std::ptr::null_mut(),
        };
        let uri = CString::new(format!("file://{}/resources", dir.display())).unwrap();
        let name = CString::new("import").unwrap();
        let guid = CString::new(guid).unwrap();
        let c = instantiate(name.as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0);
        assert!(!c.is_null());
        let rpm = 1800.0;
        assert_eq!(set(c, &vr("initial_rpm"), 1, &rpm), 0);
        assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(enter(c), 0);
        assert_eq!(exit(c), 0);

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
            assert_eq!(set(c, &vr("engine_torque"), 1, &torque), 0);
            assert_eq!(do_step(c, t, h, 1), 0);
            for _ in 0..10 {
                sim.step(torque).unwrap();
            }
            for &(r, n) in &outputs {
                let mut v = 0.0;
                assert_eq!(get(c, &r, 1, &mut v), 0);
                worst = worst.max((v - sim.speed(n)).abs());
            }
        }
        assert_eq!(worst, 0.0, "FMU and native Simulator differ by {worst}");
        free(c);
    }
    std::fs::remove_dir_all(&out).ok();
}
