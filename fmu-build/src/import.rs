//! A minimal FMI 2.0 co-simulation importer over `libloading`: enough to step unpacked
//! Driveline and Engine FMUs from Rust and couple them (the main job and the import tests),
//! with input and output derivatives, independently of the library's own Rust API. The only
//! `unsafe` of the packager lives here.
//!
//! rust-fmi's `fmi` crate (0.8) is not used: its FMI 2 co-simulation instance offers neither
//! `fmi2SetRealInputDerivatives` nor `fmi2GetRealOutputDerivatives` and keeps its binding
//! private, and the coupling of the engine and the driveline needs both; its fmi-sys also
//! needs libclang to build. The function types are the header's, on the types of
//! [`driveline::fmi::headers`], and with the feature `standard-headers` the compiler checks
//! them against fmi-sys's bindings of `fmi2FunctionTypes.h`.

use driveline::fmi::headers::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2Component, fmi2Integer, fmi2Status, fmi2String,
    fmi2Type, fmi2ValueReference,
};
use std::ffi::CString;
use std::path::Path;

type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type Simple = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type Setup =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> fmi2Status;
type GetReal =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut f64) -> fmi2Status;
type SetReal =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const f64) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, f64, f64, fmi2Boolean) -> fmi2Status;
type SetDerivatives = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *const f64,
) -> fmi2Status;
type GetDerivatives = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *mut f64,
) -> fmi2Status;
type Free = unsafe extern "C" fn(fmi2Component);

/// Each function type is the one `fmi2FunctionTypes.h` declares for the function it is read as.
#[cfg(feature = "standard-headers")]
const _: () = {
    use fmi_sys::fmi2::*;
    let _: fn(Option<Instantiate>) -> fmi2InstantiateTYPE = |f| f;
    let _: fn(Option<Setup>) -> fmi2SetupExperimentTYPE = |f| f;
    let _: fn(Option<Simple>) -> fmi2EnterInitializationModeTYPE = |f| f;
    let _: fn(Option<Simple>) -> fmi2ExitInitializationModeTYPE = |f| f;
    let _: fn(Option<GetReal>) -> fmi2GetRealTYPE = |f| f;
    let _: fn(Option<SetReal>) -> fmi2SetRealTYPE = |f| f;
    let _: fn(Option<DoStep>) -> fmi2DoStepTYPE = |f| f;
    let _: fn(Option<SetDerivatives>) -> fmi2SetRealInputDerivativesTYPE = |f| f;
    let _: fn(Option<GetDerivatives>) -> fmi2GetRealOutputDerivativesTYPE = |f| f;
    let _: fn(Option<Free>) -> fmi2FreeInstanceTYPE = |f| f;
};

/// A failed FMI call: the function and the status it returned.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The library or one of its symbols could not be loaded.
    #[error("loading the FMU binary: {0}")]
    Load(#[from] libloading::Error),
    /// A string argument contained a NUL byte.
    #[error("argument contains a NUL byte: {0}")]
    Nul(#[from] std::ffi::NulError),
    /// `fmi2Instantiate` returned null.
    #[error("fmi2Instantiate returned no instance")]
    Instantiate,
    /// A function returned a status other than fmi2OK.
    #[error("{function} returned status {status}")]
    Status {
        /// FMI function.
        function: &'static str,
        /// Its fmi2Status.
        status: fmi2Status,
    },
}

/// One instance of an unpacked FMI 2 co-simulation FMU, in initialization or step mode.
pub struct Fmu2 {
    instance: fmi2Component,
    get: GetReal,
    set: SetReal,
    step: DoStep,
    set_derivatives: SetDerivatives,
    get_derivatives: GetDerivatives,
    enter: Simple,
    exit: Simple,
    setup: Setup,
    free: Free,
    _lib: libloading::Library,
}

/// fmi2OK and fmi2Warning (the FMU has logged a remark, the call succeeded) are success.
fn check(function: &'static str, status: fmi2Status) -> Result<(), ImportError> {
    match status {
        0 | 1 => Ok(()),
        status => Err(ImportError::Status { function, status }),
    }
}

impl Fmu2 {
    /// Loads `binaries/linux64/<identifier>.so` of the unpacked FMU in `dir` and instantiates
    /// it (co-simulation, no logging).
    pub fn instantiate(dir: &Path, identifier: &str, guid: &str) -> Result<Fmu2, ImportError> {
        let binary = dir.join(format!("binaries/linux64/{identifier}.so"));
        // SAFETY: the library is a Driveline FMU; its initialisers have no preconditions.
        let lib = unsafe { libloading::Library::new(binary)? };
        // SAFETY: each symbol has the FMI 2.0 signature declared by the type it is read as.
        let (instantiate, setup, enter, exit, get, set, step, free) = unsafe {
            (
                *lib.get::<Instantiate>(b"fmi2Instantiate")?,
                *lib.get::<Setup>(b"fmi2SetupExperiment")?,
                *lib.get::<Simple>(b"fmi2EnterInitializationMode")?,
                *lib.get::<Simple>(b"fmi2ExitInitializationMode")?,
                *lib.get::<GetReal>(b"fmi2GetReal")?,
                *lib.get::<SetReal>(b"fmi2SetReal")?,
                *lib.get::<DoStep>(b"fmi2DoStep")?,
                *lib.get::<Free>(b"fmi2FreeInstance")?,
            )
        };
        // SAFETY: as above.
        let (set_derivatives, get_derivatives) = unsafe {
            (
                *lib.get::<SetDerivatives>(b"fmi2SetRealInputDerivatives")?,
                *lib.get::<GetDerivatives>(b"fmi2GetRealOutputDerivatives")?,
            )
        };
        let callbacks = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let uri = CString::new(format!("file://{}/resources", dir.display()))?;
        let name = CString::new("rust-import")?;
        let guid = CString::new(guid)?;
        // SAFETY: valid NUL-terminated strings and a callbacks struct that outlive the call
        // (the FMU copies what it keeps).
        let instance = unsafe {
            instantiate(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                uri.as_ptr(),
                &callbacks,
                0,
                0,
            )
        };
        if instance.is_null() {
            return Err(ImportError::Instantiate);
        }
        Ok(Fmu2 {
            instance,
            get,
            set,
            step,
            set_derivatives,
            get_derivatives,
            enter,
            exit,
            setup,
            free,
            _lib: lib,
        })
    }

    /// `fmi2SetupExperiment` (start time 0, no tolerance, no stop time), then enter and exit
    /// initialization mode.
    pub fn initialize(&mut self) -> Result<(), ImportError> {
        self.enter_initialization()?;
        self.exit_initialization()
    }

    /// `fmi2SetupExperiment` (start time 0, no tolerance, no stop time), then
    /// `fmi2EnterInitializationMode`: inputs set now are the initial state's.
    pub fn enter_initialization(&mut self) -> Result<(), ImportError> {
        // SAFETY: `instance` is live until drop; the functions take it and plain values.
        unsafe {
            check(
                "fmi2SetupExperiment",
                (self.setup)(self.instance, 0, 0.0, 0.0, 0, 0.0),
            )?;
            check("fmi2EnterInitializationMode", (self.enter)(self.instance))
        }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&mut self) -> Result<(), ImportError> {
        // SAFETY: `instance` is live until drop.
        check("fmi2ExitInitializationMode", unsafe {
            (self.exit)(self.instance)
        })
    }

    /// `fmi2SetReal` of one variable.
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ImportError> {
        // SAFETY: one value reference and one value, both valid for the call.
        check("fmi2SetReal", unsafe {
            (self.set)(self.instance, &vr, 1, &value)
        })
    }

    /// `fmi2GetReal` of one variable.
    pub fn get_real(&mut self, vr: u32) -> Result<f64, ImportError> {
        let mut value = 0.0;
        // SAFETY: one value reference in, one writable f64 out.
        check("fmi2GetReal", unsafe {
            (self.get)(self.instance, &vr, 1, &mut value)
        })?;
        Ok(value)
    }

    /// `fmi2GetReal` of the variables `vrs` into `values` in one call, as a master reads its
    /// outputs (the shorter of the two slices is the count).
    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), ImportError> {
        let n = vrs.len().min(values.len());
        // SAFETY: `n` value references readable and `n` f64 writable, both for the call.
        check("fmi2GetReal", unsafe {
            (self.get)(self.instance, vrs.as_ptr(), n, values.as_mut_ptr())
        })
    }

    /// `fmi2SetRealInputDerivatives` of one input: its first time derivative for the next
    /// step.
    pub fn set_input_derivative(&mut self, vr: u32, value: f64) -> Result<(), ImportError> {
        // SAFETY: one value reference, order and value, valid for the call.
        check("fmi2SetRealInputDerivatives", unsafe {
            (self.set_derivatives)(self.instance, &vr, 1, &1, &value)
        })
    }

    /// `fmi2GetRealOutputDerivatives` of one output: its first time derivative.
    pub fn output_derivative(&mut self, vr: u32) -> Result<f64, ImportError> {
        let mut value = 0.0;
        // SAFETY: one value reference and order in, one writable f64 out.
        check("fmi2GetRealOutputDerivatives", unsafe {
            (self.get_derivatives)(self.instance, &vr, 1, &1, &mut value)
        })?;
        Ok(value)
    }

    /// `fmi2DoStep` from `t` over `h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), ImportError> {
        // SAFETY: `instance` is live; plain values.
        check("fmi2DoStep", unsafe { (self.step)(self.instance, t, h, 1) })
    }
}

impl Drop for Fmu2 {
    fn drop(&mut self) {
        // SAFETY: the instance came from fmi2Instantiate of this library, freed once, before
        // the library is unloaded (fields drop after this body).
        unsafe { (self.free)(self.instance) }
    }
}

/// The `guid` attribute of an unpacked FMU's modelDescription.xml.
pub fn guid(dir: &Path) -> std::io::Result<String> {
    let md = std::fs::read_to_string(dir.join("modelDescription.xml"))?;
    md.split("guid=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .map(str::to_string)
        .ok_or_else(|| std::io::Error::other("modelDescription.xml has no guid"))
}
