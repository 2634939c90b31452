//! FMI 2.0 C ABI: every function of `fmi2Functions.h` (common, co-simulation and, returning an
//! error, model exchange). Each checks its arguments and hands on to [`Slave`] through
//! [`guard`].

use super::headers::{
    fmi2Boolean as Fmi2Boolean, fmi2CallbackFunctions as CallbackFunctions,
    fmi2Component as Component, fmi2EventInfo, fmi2Integer, fmi2Status as Fmi2Status,
    fmi2StatusKind as StatusKind, fmi2Type, fmi2ValueReference as Vr,
};
use super::unit::{SlaveError, Status};
use super::variables::VarType;
use super::{
    Call, Instance, Logger, Phase, c_str, category_names, fmu_state, guard, instantiate_slave,
    log_without_instance, null_argument, path_from_file_uri, slice, slice_mut,
};
use std::ffi::{c_char, c_void};

fn st(s: Status) -> Fmi2Status {
    s as Fmi2Status
}

/// Runs `body` on the instance behind `c` under the guard.
fn with(
    c: Component,
    call: Call,
    name: &'static str,
    body: impl FnOnce(&mut Instance) -> Result<Status, SlaveError>,
) -> Fmi2Status {
    // SAFETY: `c` comes from the importer, which by the FMI contract passes null or a live
    // instance returned by fmi2Instantiate, from one thread at a time.
    st(unsafe { guard(c, call, name, body) })
}

/// `fmi2GetTypesPlatform`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: reads the model from the resources folder and checks the GUID.
///
/// # Safety
/// The arguments follow the FMI 2.0 contract: strings NUL-terminated or null, `functions`
/// null or a valid `fmi2CallbackFunctions`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: fmi2Type,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Component {
    let result = std::panic::catch_unwind(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null and valid by the contract; the two fields are copied out now.
        let (cb, env) = unsafe { ((*functions).logger, (*functions).componentEnvironment) };
        let logger = Logger::Fmi2(cb, env);
        // SAFETY: NUL-terminated or null by the contract.
        let name = unsafe { c_str(instance_name) }
            .unwrap_or("Driveline")
            .to_string();
        let fail = |msg: String| {
            log_without_instance(&logger, &name, &format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        };
        if fmu_type != 1 {
            return fail(format!(
                "fmuType {fmu_type}: this FMU supports co-simulation (1) only"
            ));
        }
        // SAFETY: as above.
        let Some(uri) = (unsafe { c_str(resource_location) }) else {
            return fail("fmuResourceLocation is null or not UTF-8".into());
        };
        let Some(dir) = path_from_file_uri(uri) else {
            return fail(format!("fmuResourceLocation '{uri}' is not a file:// URI"));
        };
        // SAFETY: as above.
        let token = unsafe { c_str(guid) };
        match instantiate_slave(&dir, token) {
            Ok(slave) => {
                let inst = Instance::new(&name, Logger::Fmi2(cb, env), logging_on != 0, slave);
                Box::into_raw(Box::new(inst)) as Component
            }
            Err(msg) => fail(msg),
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is null or a live instance, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if !c.is_null() {
        // SAFETY: a live `Box<Instance>` from fmi2Instantiate, freed exactly once.
        let _ = std::panic::catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Instance) }));
    }
}

/// `fmi2SetDebugLogging`: debug logging and the log categories ([`super::Instance::set_debug_logging`]).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetDebugLogging(
    c: Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    with(c, Call::SetDebugLogging, "fmi2SetDebugLogging", |i| {
        // SAFETY: `n` category strings by the contract.
        let names = unsafe { category_names(n, categories) }?;
        i.set_debug_logging(logging_on != 0, &names)?;
        Ok(Status::Ok)
    })
}

/// `fmi2SetupExperiment`: the start time and the stop time (no step goes past it); the
/// tolerance is not used (fixed internal step).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: Component,
    _tol_defined: Fmi2Boolean,
    _tol: f64,
    start: f64,
    stop_defined: Fmi2Boolean,
    stop: f64,
) -> Fmi2Status {
    with(c, Call::SetupExperiment, "fmi2SetupExperiment", |i| {
        i.slave.set_start_time(start)?;
        i.slave.set_stop_time((stop_defined != 0).then_some(stop))?;
        i.last_successful_time = start;
        Ok(Status::Ok)
    })
}

/// `fmi2EnterInitializationMode`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: Component) -> Fmi2Status {
    with(
        c,
        Call::EnterInitializationMode,
        "fmi2EnterInitializationMode",
        |i| {
            i.phase = Phase::Initialization;
            Ok(Status::Ok)
        },
    )
}

/// `fmi2ExitInitializationMode`: applies the parameters and builds the engine.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: Component) -> Fmi2Status {
    with(
        c,
        Call::ExitInitializationMode,
        "fmi2ExitInitializationMode",
        |i| i.exit_initialization("fmi2ExitInitializationMode"),
    )
}

/// `fmi2Terminate`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: Component) -> Fmi2Status {
    with(c, Call::Terminate, "fmi2Terminate", |i| {
        i.phase = Phase::Terminated;
        Ok(Status::Ok)
    })
}

/// `fmi2Reset`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: Component) -> Fmi2Status {
    with(c, Call::Reset, "fmi2Reset", |i| {
        i.slave.reset();
        i.phase = Phase::Instantiated;
        Ok(Status::Ok)
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or are unused when `nvr` is 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    value: *mut f64,
) -> Fmi2Status {
    with(c, Call::GetValues, "fmi2GetReal", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        // SAFETY: `nvr` writable elements by the contract.
        let out = unsafe { slice_mut(value, nvr) }.ok_or_else(|| null_argument("value"))?;
        i.slave.get(vrs, out, VarType::Real)?;
        Ok(Status::Ok)
    })
}

/// `fmi2GetInteger` (`solver.modes`).
///
/// # Safety
/// As [`fmi2GetReal`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    value: *mut fmi2Integer,
) -> Fmi2Status {
    with(c, Call::GetValues, "fmi2GetInteger", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        // SAFETY: `nvr` writable elements by the contract.
        let out = unsafe { slice_mut(value, nvr) }.ok_or_else(|| null_argument("value"))?;
        let mut tmp = vec![0.0; nvr];
        i.slave.get(vrs, &mut tmp, VarType::Integer)?;
        for (o, t) in out.iter_mut().zip(tmp) {
            *o = t as fmi2Integer;
        }
        Ok(Status::Ok)
    })
}

/// `fmi2GetBoolean`: the FMU has no Boolean variables.
///
/// # Safety
/// As [`fmi2GetReal`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    _value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with(c, Call::GetValues, "fmi2GetBoolean", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        i.slave.no_variables_of_type(vrs, "Boolean")?;
        Ok(Status::Ok)
    })
}

/// `fmi2GetString`: the FMU has no String variables.
///
/// # Safety
/// As [`fmi2GetReal`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    _value: *mut *const c_char,
) -> Fmi2Status {
    with(c, Call::GetValues, "fmi2GetString", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        i.slave.no_variables_of_type(vrs, "String")?;
        Ok(Status::Ok)
    })
}

/// `fmi2SetReal`: the input any time, parameters before initialization.
///
/// # Safety
/// As [`fmi2GetReal`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    with(c, Call::SetValues, "fmi2SetReal", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        // SAFETY: `nvr` elements by the contract.
        let vals = unsafe { slice(value, nvr) }.ok_or_else(|| null_argument("value"))?;
        i.slave.set(vrs, vals, VarType::Real)?;
        Ok(Status::Ok)
    })
}

/// `fmi2SetRealInputDerivatives` (`canInterpolateInputs`): derivatives of order 1 or 2 of
/// the inputs for the next communication step ([`super::slave::Slave::set_input_derivatives`]);
/// the same restrictions as `fmi2SetReal`.
///
/// # Safety
/// `vr`, `order` and `value` point to `nvr` elements each (or are null with `nvr` = 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const f64,
) -> Fmi2Status {
    with(c, Call::SetValues, "fmi2SetRealInputDerivatives", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        // SAFETY: `nvr` elements by the contract.
        let orders = unsafe { slice(order, nvr) }.ok_or_else(|| null_argument("order"))?;
        // SAFETY: `nvr` elements by the contract.
        let vals = unsafe { slice(value, nvr) }.ok_or_else(|| null_argument("value"))?;
        i.slave.set_input_derivatives(vrs, orders, vals)?;
        Ok(Status::Ok)
    })
}

/// `fmi2SetInteger` (`solver.modes`).
///
/// # Safety
/// As [`fmi2GetReal`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    value: *const fmi2Integer,
) -> Fmi2Status {
    with(c, Call::SetValues, "fmi2SetInteger", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        // SAFETY: `nvr` elements by the contract.
        let vals = unsafe { slice(value, nvr) }.ok_or_else(|| null_argument("value"))?;
        let vals: Vec<f64> = vals.iter().map(|&x| x as f64).collect();
        i.slave.set(vrs, &vals, VarType::Integer)?;
        Ok(Status::Ok)
    })
}

/// `fmi2SetBoolean`: the FMU has no Boolean variables.
///
/// # Safety
/// As [`fmi2GetReal`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    _value: *const Fmi2Boolean,
) -> Fmi2Status {
    with(c, Call::SetValues, "fmi2SetBoolean", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        i.slave.no_variables_of_type(vrs, "Boolean")?;
        Ok(Status::Ok)
    })
}

/// `fmi2SetString`: the FMU has no String variables.
///
/// # Safety
/// As [`fmi2GetReal`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    _value: *const *const c_char,
) -> Fmi2Status {
    with(c, Call::SetValues, "fmi2SetString", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        i.slave.no_variables_of_type(vrs, "String")?;
        Ok(Status::Ok)
    })
}

/// `fmi2GetFMUstate`: a new state, or overwrites `*state` when it is one already.
///
/// # Safety
/// `state` points to a writable handle, null or from this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, state: *mut *mut c_void) -> Fmi2Status {
    with(c, Call::FmuState, "fmi2GetFMUstate", |i| {
        // SAFETY: a single writable handle that is null or a live state, by the contract.
        unsafe { fmu_state::get(i, state, "FMUstate") }
    })
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `state` is a live state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, state: *mut c_void) -> Fmi2Status {
    with(c, Call::FmuState, "fmi2SetFMUstate", |i| {
        // SAFETY: a live state of this FMU by the contract (magic-checked).
        unsafe { fmu_state::set(i, state) }
    })
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// `state` points to a handle that is null or a live state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, state: *mut *mut c_void) -> Fmi2Status {
    with(c, Call::FmuState, "fmi2FreeFMUstate", |_| {
        // SAFETY: a handle that is null or a live state, by the contract.
        unsafe { fmu_state::free(state) }
    })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `state` is a live state; `size` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Component,
    state: *mut c_void,
    size: *mut usize,
) -> Fmi2Status {
    with(c, Call::FmuState, "fmi2SerializedFMUstateSize", |_| {
        // SAFETY: a live state and a writable size, by the contract.
        unsafe { fmu_state::size(state, size) }
    })
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// `state` is a live state; `buffer` holds `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Component,
    state: *mut c_void,
    buffer: *mut c_char,
    size: usize,
) -> Fmi2Status {
    with(c, Call::FmuState, "fmi2SerializeFMUstate", |_| {
        // SAFETY: a live state and `size` writable bytes, by the contract.
        unsafe { fmu_state::serialize(state, buffer as *mut u8, size) }
    })
}

/// `fmi2DeSerializeFMUstate`: checks version and checksum.
///
/// # Safety
/// `buffer` holds `size` bytes; `state` points to a writable handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Component,
    buffer: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> Fmi2Status {
    with(c, Call::FmuState, "fmi2DeSerializeFMUstate", |_| {
        // SAFETY: `size` readable bytes and one writable handle, by the contract.
        unsafe { fmu_state::deserialize(buffer as *const u8, size, state, "FMUstate") }
    })
}

/// `fmi2DoStep`: the internal steps of `h` (the last one shortened to fit) with the input held.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(
    c: Component,
    t: f64,
    h: f64,
    _no_set_prior: Fmi2Boolean,
) -> Fmi2Status {
    with(c, Call::DoStep, "fmi2DoStep", |i| {
        i.do_step("fmi2DoStep", t, h)
    })
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` (2).
///
/// # Safety
/// `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Component,
    kind: StatusKind,
    value: *mut f64,
) -> Fmi2Status {
    with(c, Call::GetStatus, "fmi2GetRealStatus", |i| {
        // SAFETY: one writable element.
        let out = unsafe { slice_mut(value, 1) }.ok_or_else(|| null_argument("value"))?;
        if kind != 2 {
            return Err(SlaveError::StatusUnavailable(format!(
                "status kind {kind}: only fmi2LastSuccessfulTime (2) is a Real status"
            )));
        }
        out[0] = i.last_successful_time;
        Ok(Status::Ok)
    })
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` (3), true after a failed step (the slave cannot
/// go on from it: a master like fmpy's then ends the run at `fmi2LastSuccessfulTime`).
///
/// # Safety
/// `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Component,
    kind: StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with(c, Call::GetStatus, "fmi2GetBooleanStatus", |i| {
        // SAFETY: one writable element.
        let out = unsafe { slice_mut(value, 1) }.ok_or_else(|| null_argument("value"))?;
        if kind != 3 {
            return Err(SlaveError::StatusUnavailable(format!(
                "status kind {kind}: only fmi2Terminated (3) is a Boolean status"
            )));
        }
        out[0] = Fmi2Boolean::from(i.phase == Phase::StepFailed);
        Ok(Status::Ok)
    })
}

/// Exports an FMI 2 function this FMU does not support: it logs and returns Error.
macro_rules! unsupported {
    ($name:ident, $why:literal $(, $arg:ident : $ty:ty)*) => {
        #[doc = concat!("`", stringify!($name), "`: not supported (", $why, "); returns Error.")]
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(c: Component $(, $arg: $ty)*) -> Fmi2Status {
            $(let _ = $arg;)*
            with(c, Call::Unsupported, stringify!($name), |_| Err(SlaveError::Unsupported($why)))
        }
    };
}

unsupported!(fmi2GetDirectionalDerivative, "no directional derivatives", a: *const Vr, b: usize, d: *const Vr, e: usize, f: *const f64, g: *mut f64);
unsupported!(fmi2CancelStep, "fmi2DoStep never returns fmi2Pending");

/// Exports an FMI 2 status query this FMU has nothing to answer with: it returns Discard, as
/// the standard asks ("fmi2Discard is returned also if the slave is not able to return the
/// required status information"), and leaves the instance as it was.
macro_rules! no_status {
    ($name:ident, $why:literal, $ty:ty) => {
        #[doc = concat!("`", stringify!($name), "`: ", $why, "; returns Discard.")]
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(c: Component, kind: StatusKind, value: $ty) -> Fmi2Status {
            let _ = value;
            with(c, Call::GetStatus, stringify!($name), |_| {
                Err(SlaveError::StatusUnavailable(format!(
                    "status kind {kind}: {}",
                    $why
                )))
            })
        }
    };
}

no_status!(
    fmi2GetStatus,
    "fmi2DoStep never returns fmi2Pending",
    *mut Fmi2Status
);
no_status!(
    fmi2GetIntegerStatus,
    "no Integer status is defined",
    *mut fmi2Integer
);
no_status!(
    fmi2GetStringStatus,
    "fmi2DoStep never returns fmi2Pending",
    *mut *const c_char
);
unsupported!(fmi2EnterEventMode, "co-simulation only, no model exchange");
unsupported!(fmi2NewDiscreteStates, "co-simulation only, no model exchange", a: *mut fmi2EventInfo);
unsupported!(
    fmi2EnterContinuousTimeMode,
    "co-simulation only, no model exchange"
);
unsupported!(fmi2CompletedIntegratorStep, "co-simulation only, no model exchange", a: Fmi2Boolean, b: *mut Fmi2Boolean, d: *mut Fmi2Boolean);
unsupported!(fmi2SetTime, "co-simulation only, no model exchange", a: f64);
unsupported!(fmi2SetContinuousStates, "co-simulation only, no model exchange", a: *const f64, b: usize);
unsupported!(fmi2GetDerivatives, "co-simulation only, no model exchange", a: *mut f64, b: usize);
unsupported!(fmi2GetEventIndicators, "co-simulation only, no model exchange", a: *mut f64, b: usize);
unsupported!(fmi2GetContinuousStates, "co-simulation only, no model exchange", a: *mut f64, b: usize);
unsupported!(fmi2GetNominalsOfContinuousStates, "co-simulation only, no model exchange", a: *mut f64, b: usize);

/// `fmi2GetRealOutputDerivatives`: the outputs' time derivatives of `order` at the current
/// time (the engine FMU: order 1; the driveline's maxOutputDerivativeOrder is 0: an Error).
///
/// # Safety
/// `vr`, `order` and `value` point to `nvr` elements each (or are null with `nvr` = 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Component,
    vr: *const Vr,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut f64,
) -> Fmi2Status {
    with(c, Call::GetValues, "fmi2GetRealOutputDerivatives", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("vr"))?;
        // SAFETY: `nvr` elements by the contract.
        let orders = unsafe { slice(order, nvr) }.ok_or_else(|| null_argument("order"))?;
        // SAFETY: `nvr` writable elements by the contract.
        let out = unsafe { slice_mut(value, nvr) }.ok_or_else(|| null_argument("value"))?;
        i.slave.get_output_derivatives(vrs, orders, out)?;
        Ok(Status::Ok)
    })
}

/// Every export has the type that the standard's header gives it (`fmi2FunctionTypes.h`, as
/// fmi-sys binds it): a signature that departs from the standard does not compile.
#[cfg(feature = "standard-headers")]
const _: () = {
    use super::headers::*;
    let _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
    let _: fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
    let _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    let _: fmi2DoStepTYPE = Some(fmi2DoStep);
    let _: fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
    let _: fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
    let _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    let _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    let _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    let _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    let _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    let _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    let _: fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
    let _: fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
    let _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    let _: fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
    let _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    let _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    let _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    let _: fmi2GetNominalsOfContinuousStatesTYPE = Some(fmi2GetNominalsOfContinuousStates);
    let _: fmi2GetRealTYPE = Some(fmi2GetReal);
    let _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    let _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    let _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
    let _: fmi2GetStringTYPE = Some(fmi2GetString);
    let _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
    let _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    let _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
    let _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
    let _: fmi2NewDiscreteStatesTYPE = Some(fmi2NewDiscreteStates);
    let _: fmi2ResetTYPE = Some(fmi2Reset);
    let _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    let _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    let _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    let _: fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
    let _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    let _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    let _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    let _: fmi2SetRealTYPE = Some(fmi2SetReal);
    let _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    let _: fmi2SetStringTYPE = Some(fmi2SetString);
    let _: fmi2SetTimeTYPE = Some(fmi2SetTime);
    let _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    let _: fmi2TerminateTYPE = Some(fmi2Terminate);
};
