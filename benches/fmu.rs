//! Cost of one fmi2DoStep through the C ABI (1 ms communication step = 10 internal steps of
//! 1e-4 s, default model, 20 modes), against the same 10 native Simulator steps.

use criterion::{Criterion, criterion_group, criterion_main};
use driveline::model::Model;
use driveline::transient::{Simulator, SolverOptions};
use std::ffi::{CString, c_char, c_int, c_uint, c_void};
use std::path::Path;

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const [*const c_void; 5],
    c_int,
    c_int,
) -> *mut c_void;
type Simple = unsafe extern "C" fn(*mut c_void) -> c_int;
type SetReal = unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *const f64) -> c_int;
type DoStep = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model_path = root.join("examples/compact_fwd_car.toml");
    let lib_path = std::env::current_exe()
        .unwrap()
        .parent()
        .unwrap()
        .join("libdriveline.so");
    let out = std::env::temp_dir().join(format!("driveline-fmu-bench-{}", std::process::id()));
    let fmus = fmu_build::package(&model_path, &lib_path, &out).unwrap();
    let dir = out.join("unpacked");
    zip::ZipArchive::new(std::fs::File::open(&fmus[0]).unwrap())
        .unwrap()
        .extract(&dir)
        .unwrap();
    let md = std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap();
    let guid = CString::new(
        md.split("guid=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap(),
    )
    .unwrap();
    let model = Model::from_path(&model_path).unwrap();
    let table = fmu_build::variable_table(&model);
    let torque_vr = table.by_name("engine_torque").unwrap().value_reference;

    // SAFETY: our own library with the FMI 2 signatures declared above.
    unsafe {
        let lib = libloading::Library::new(dir.join("binaries/linux64/Driveline.so")).unwrap();
        let instantiate: libloading::Symbol<Instantiate> = lib.get(b"fmi2Instantiate").unwrap();
        let enter: libloading::Symbol<Simple> = lib.get(b"fmi2EnterInitializationMode").unwrap();
        let exit: libloading::Symbol<Simple> = lib.get(b"fmi2ExitInitializationMode").unwrap();
        let set: libloading::Symbol<SetReal> = lib.get(b"fmi2SetReal").unwrap();
        let do_step: libloading::Symbol<DoStep> = lib.get(b"fmi2DoStep").unwrap();
        let cb = [std::ptr::null(); 5];
        let uri = CString::new(format!("file://{}/resources", dir.display())).unwrap();
        let name = CString::new("bench").unwrap();
        let inst = instantiate(name.as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0);
        assert!(!inst.is_null());
        assert_eq!(enter(inst), 0);
        assert_eq!(exit(inst), 0);
        let mut t = 0.0;
        let mut k = 0u64;
        c.bench_function("fmi2DoStep 1 ms (10 x 1e-4 s, 20 modes)", |b| {
            b.iter(|| {
                let torque = 60.0 + 20.0 * (k as f64 * 0.3).sin();
                assert_eq!(set(inst, &torque_vr, 1, &torque), 0);
                assert_eq!(do_step(inst, t, 1e-3, 1), 0);
                k += 1;
                t = k as f64 * 1e-3;
            })
        });
    }
    let mut sim = Simulator::new(&model, SolverOptions::default()).unwrap();
    sim.initialize(1000.0, 0.0).unwrap();
    let mut k = 0u64;
    c.bench_function("native 10 x Simulator::step (1e-4 s, 20 modes)", |b| {
        b.iter(|| {
            let torque = 60.0 + 20.0 * (k as f64 * 0.3).sin();
            for _ in 0..10 {
                sim.step(torque).unwrap();
            }
            k += 1;
        })
    });
    std::fs::remove_dir_all(&out).ok();
}

criterion_group!(benches, bench);
criterion_main!(benches);
