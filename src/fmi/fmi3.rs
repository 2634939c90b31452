//! FMI 3.0 C ABI: every function of `fmi3Functions.h`. Co-simulation without event mode;
//! model exchange, scheduled execution, clocks and derivatives log and return Error. Each
//! function checks its arguments and hands on to [`Slave`](super::slave::Slave) through
//! [`guard`].

use super::headers::{
    fmi3ClockUpdateCallback, fmi3DependencyKind, fmi3Instance as Inst,
    fmi3IntermediateUpdateCallback, fmi3IntervalQualifier, fmi3LockPreemptionCallback,
    fmi3LogMessageCallback, fmi3Status as Fmi3Status, fmi3UnlockPreemptionCallback,
    fmi3ValueReference as Vr,
};
use super::unit::{SlaveError, Status};
use super::variables::VarType;
use super::{
    Call, Instance, Logger, Phase, c_str, category_names, fmu_state, guard, instantiate_slave,
    log_without_instance, null_argument, slice, slice_mut,
};
use std::ffi::{c_char, c_void};
use std::path::PathBuf;

fn with(
    c: Inst,
    call: Call,
    name: &'static str,
    body: impl FnOnce(&mut Instance) -> Result<Status, SlaveError>,
) -> Fmi3Status {
    // SAFETY: `c` comes from the importer, which by the FMI contract passes null or a live
    // instance returned by fmi3InstantiateCoSimulation, from one thread at a time.
    (unsafe { guard(c, call, name, body) }) as Fmi3Status
}

fn check_counts(nvr: usize, nvalues: usize) -> Result<(), SlaveError> {
    if nvr != nvalues {
        return Err(SlaveError::BadArgument(format!(
            "nValues = {nvalues} but nValueReferences = {nvr} (all variables are scalars)"
        )));
    }
    Ok(())
}

/// `fmi3GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3InstantiateCoSimulation`: reads the model from the resources folder (a native path)
/// and checks the instantiation token. Event mode and early return are not offered.
///
/// # Safety
/// Strings NUL-terminated or null, as the FMI 3.0 contract says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate: *const Vr,
    _n_required_intermediate: usize,
    environment: *mut c_void,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> Inst {
    let result = std::panic::catch_unwind(|| {
        let logger = Logger::Fmi3(log_message, environment);
        // SAFETY: NUL-terminated or null by the contract.
        let name = unsafe { c_str(instance_name) }
            .unwrap_or("Driveline")
            .to_string();
        let fail = |msg: String| {
            // With logging off the callback must not be called (FMI 3.0, fmi3Instantiate*).
            if logging_on {
                log_without_instance(
                    &logger,
                    &name,
                    &format!("fmi3InstantiateCoSimulation: {msg}"),
                );
            }
            std::ptr::null_mut()
        };
        if event_mode_used {
            return fail(
                "eventModeUsed = true, but this FMU has no event mode (hasEventMode = false)"
                    .into(),
            );
        }
        // SAFETY: as above.
        let Some(path) = (unsafe { c_str(resource_path) }) else {
            return fail("resourcePath is null or not UTF-8".into());
        };
        // SAFETY: as above.
        let token = unsafe { c_str(token) };
        match instantiate_slave(&PathBuf::from(path), token) {
            Ok(slave) => {
                let inst = Instance::new(
                    &name,
                    Logger::Fmi3(log_message, environment),
                    logging_on,
                    slave,
                );
                Box::into_raw(Box::new(inst)) as Inst
            }
            Err(msg) => fail(msg),
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange`: not supported, logs and returns null.
///
/// # Safety
/// Strings NUL-terminated or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: *const c_char,
    _token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    environment: *mut c_void,
    log_message: fmi3LogMessageCallback,
) -> Inst {
    // SAFETY: NUL-terminated or null.
    let name = unsafe { c_str(instance_name) }.unwrap_or("Driveline");
    if logging_on {
        log_without_instance(
            &Logger::Fmi3(log_message, environment),
            name,
            "fmi3InstantiateModelExchange: this FMU supports co-simulation only",
        );
    }
    std::ptr::null_mut()
}

/// `fmi3InstantiateScheduledExecution`: not supported, logs and returns null.
///
/// # Safety
/// Strings NUL-terminated or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: *const c_char,
    _token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    environment: *mut c_void,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock: fmi3LockPreemptionCallback,
    _unlock: fmi3UnlockPreemptionCallback,
) -> Inst {
    // SAFETY: NUL-terminated or null.
    let name = unsafe { c_str(instance_name) }.unwrap_or("Driveline");
    if logging_on {
        log_without_instance(
            &Logger::Fmi3(log_message, environment),
            name,
            "fmi3InstantiateScheduledExecution: this FMU supports co-simulation only",
        );
    }
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`.
///
/// # Safety
/// `c` is null or a live instance, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(c: Inst) {
    if !c.is_null() {
        // SAFETY: a live `Box<Instance>` from the instantiate function, freed exactly once.
        let _ = std::panic::catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Instance) }));
    }
}

/// `fmi3SetDebugLogging`: debug logging and the log categories ([`super::Instance::set_debug_logging`]).
#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetDebugLogging(
    c: Inst,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Fmi3Status {
    with(c, Call::SetDebugLogging, "fmi3SetDebugLogging", |i| {
        // SAFETY: `n` category strings by the contract.
        let names = unsafe { category_names(n, categories) }?;
        i.set_debug_logging(logging_on, &names)?;
        Ok(Status::Ok)
    })
}

/// `fmi3EnterInitializationMode`: the start time and the stop time (no step goes past it); the
/// tolerance is not used (fixed internal step).
#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    c: Inst,
    _tol_defined: bool,
    _tol: f64,
    start: f64,
    stop_defined: bool,
    stop: f64,
) -> Fmi3Status {
    with(
        c,
        Call::EnterInitializationMode,
        "fmi3EnterInitializationMode",
        |i| {
            i.slave.set_start_time(start)?;
            i.slave.set_stop_time(stop_defined.then_some(stop))?;
            i.phase = Phase::Initialization;
            Ok(Status::Ok)
        },
    )
}

/// `fmi3ExitInitializationMode`: builds the engine and enters step mode.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(c: Inst) -> Fmi3Status {
    with(
        c,
        Call::ExitInitializationMode,
        "fmi3ExitInitializationMode",
        |i| i.exit_initialization("fmi3ExitInitializationMode"),
    )
}

/// `fmi3Terminate`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3Terminate(c: Inst) -> Fmi3Status {
    with(c, Call::Terminate, "fmi3Terminate", |i| {
        i.phase = Phase::Terminated;
        Ok(Status::Ok)
    })
}

/// `fmi3Reset`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3Reset(c: Inst) -> Fmi3Status {
    with(c, Call::Reset, "fmi3Reset", |i| {
        i.slave.reset();
        i.phase = Phase::Instantiated;
        Ok(Status::Ok)
    })
}

/// `fmi3GetFloat64`.
///
/// # Safety
/// `vr` holds `nvr` elements, `values` `nvalues` writable ones.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    c: Inst,
    vr: *const Vr,
    nvr: usize,
    values: *mut f64,
    nvalues: usize,
) -> Fmi3Status {
    with(c, Call::GetValues, "fmi3GetFloat64", |i| {
        check_counts(nvr, nvalues)?;
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("valueReferences"))?;
        // SAFETY: `nvalues` writable elements by the contract.
        let out = unsafe { slice_mut(values, nvalues) }.ok_or_else(|| null_argument("values"))?;
        i.slave.get(vrs, out, VarType::Real)?;
        Ok(Status::Ok)
    })
}

/// `fmi3SetFloat64`.
///
/// # Safety
/// As [`fmi3GetFloat64`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    c: Inst,
    vr: *const Vr,
    nvr: usize,
    values: *const f64,
    nvalues: usize,
) -> Fmi3Status {
    with(c, Call::SetValues, "fmi3SetFloat64", |i| {
        check_counts(nvr, nvalues)?;
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("valueReferences"))?;
        // SAFETY: `nvalues` elements by the contract.
        let vals = unsafe { slice(values, nvalues) }.ok_or_else(|| null_argument("values"))?;
        i.slave.set(vrs, vals, VarType::Real)?;
        Ok(Status::Ok)
    })
}

/// `fmi3GetInt32` (`solver.modes`).
///
/// # Safety
/// As [`fmi3GetFloat64`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    c: Inst,
    vr: *const Vr,
    nvr: usize,
    values: *mut i32,
    nvalues: usize,
) -> Fmi3Status {
    with(c, Call::GetValues, "fmi3GetInt32", |i| {
        check_counts(nvr, nvalues)?;
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("valueReferences"))?;
        // SAFETY: `nvalues` writable elements by the contract.
        let out = unsafe { slice_mut(values, nvalues) }.ok_or_else(|| null_argument("values"))?;
        let mut tmp = vec![0.0; nvr];
        i.slave.get(vrs, &mut tmp, VarType::Integer)?;
        for (o, t) in out.iter_mut().zip(tmp) {
            *o = t as i32;
        }
        Ok(Status::Ok)
    })
}

/// `fmi3SetInt32` (`solver.modes`).
///
/// # Safety
/// As [`fmi3GetFloat64`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    c: Inst,
    vr: *const Vr,
    nvr: usize,
    values: *const i32,
    nvalues: usize,
) -> Fmi3Status {
    with(c, Call::SetValues, "fmi3SetInt32", |i| {
        check_counts(nvr, nvalues)?;
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("valueReferences"))?;
        // SAFETY: `nvalues` elements by the contract.
        let vals = unsafe { slice(values, nvalues) }.ok_or_else(|| null_argument("values"))?;
        let vals: Vec<f64> = vals.iter().map(|&x| x as f64).collect();
        i.slave.set(vrs, &vals, VarType::Integer)?;
        Ok(Status::Ok)
    })
}

/// Exports a getter or setter of a type the FMU has no variables of: Error for any value
/// reference, OK for none.
macro_rules! no_variables {
    ($name:ident, $call:expr, $type_name:literal, $($arg:ident : $ty:ty),*) => {
        #[doc = concat!("`", stringify!($name), "`: the FMU has no ", $type_name, " variables.")]
        ///
        /// # Safety
        /// `vr` holds `nvr` elements.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: Inst, vr: *const Vr, nvr: usize $(, $arg: $ty)*) -> Fmi3Status {
            $(let _ = $arg;)*
            with(c, $call, stringify!($name), |i| {
                // SAFETY: `nvr` elements by the contract.
                let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("valueReferences"))?;
                i.slave.no_variables_of_type(vrs, $type_name)?;
                Ok(Status::Ok)
            })
        }
    };
}

no_variables!(fmi3GetFloat32, Call::GetValues, "Float32", v: *mut f32, n: usize);
no_variables!(fmi3GetInt8, Call::GetValues, "Int8", v: *mut i8, n: usize);
no_variables!(fmi3GetUInt8, Call::GetValues, "UInt8", v: *mut u8, n: usize);
no_variables!(fmi3GetInt16, Call::GetValues, "Int16", v: *mut i16, n: usize);
no_variables!(fmi3GetUInt16, Call::GetValues, "UInt16", v: *mut u16, n: usize);
no_variables!(fmi3GetUInt32, Call::GetValues, "UInt32", v: *mut u32, n: usize);
no_variables!(fmi3GetInt64, Call::GetValues, "Int64", v: *mut i64, n: usize);
no_variables!(fmi3GetUInt64, Call::GetValues, "UInt64", v: *mut u64, n: usize);
no_variables!(fmi3GetBoolean, Call::GetValues, "Boolean", v: *mut bool, n: usize);
no_variables!(fmi3GetString, Call::GetValues, "String", v: *mut *const c_char, n: usize);
no_variables!(fmi3GetBinary, Call::GetValues, "Binary", s: *mut usize, v: *mut *const u8, n: usize);
no_variables!(fmi3GetClock, Call::GetValues, "Clock", v: *mut bool);
no_variables!(fmi3SetFloat32, Call::SetValues, "Float32", v: *const f32, n: usize);
no_variables!(fmi3SetInt8, Call::SetValues, "Int8", v: *const i8, n: usize);
no_variables!(fmi3SetUInt8, Call::SetValues, "UInt8", v: *const u8, n: usize);
no_variables!(fmi3SetInt16, Call::SetValues, "Int16", v: *const i16, n: usize);
no_variables!(fmi3SetUInt16, Call::SetValues, "UInt16", v: *const u16, n: usize);
no_variables!(fmi3SetUInt32, Call::SetValues, "UInt32", v: *const u32, n: usize);
no_variables!(fmi3SetInt64, Call::SetValues, "Int64", v: *const i64, n: usize);
no_variables!(fmi3SetUInt64, Call::SetValues, "UInt64", v: *const u64, n: usize);
no_variables!(fmi3SetBoolean, Call::SetValues, "Boolean", v: *const bool, n: usize);
no_variables!(fmi3SetString, Call::SetValues, "String", v: *const *const c_char, n: usize);
no_variables!(fmi3SetBinary, Call::SetValues, "Binary", s: *const usize, v: *const *const u8, n: usize);
no_variables!(fmi3SetClock, Call::SetValues, "Clock", v: *const bool);

/// `fmi3GetFMUState`: a new state, or overwrites `*state` when it is one already.
///
/// # Safety
/// `state` points to a writable handle, null or from this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(c: Inst, state: *mut *mut c_void) -> Fmi3Status {
    with(c, Call::FmuState, "fmi3GetFMUState", |i| {
        // SAFETY: a single writable handle that is null or a live state, by the contract.
        unsafe { fmu_state::get(i, state, "FMUState") }
    })
}

/// `fmi3SetFMUState`.
///
/// # Safety
/// `state` is a live state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(c: Inst, state: *mut c_void) -> Fmi3Status {
    with(c, Call::FmuState, "fmi3SetFMUState", |i| {
        // SAFETY: a live state of this FMU by the contract (magic-checked).
        unsafe { fmu_state::set(i, state) }
    })
}

/// `fmi3FreeFMUState`.
///
/// # Safety
/// `state` points to a handle that is null or a live state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(c: Inst, state: *mut *mut c_void) -> Fmi3Status {
    with(c, Call::FmuState, "fmi3FreeFMUState", |_| {
        // SAFETY: a handle that is null or a live state, by the contract.
        unsafe { fmu_state::free(state) }
    })
}

/// `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// `state` is a live state; `size` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    c: Inst,
    state: *mut c_void,
    size: *mut usize,
) -> Fmi3Status {
    with(c, Call::FmuState, "fmi3SerializedFMUStateSize", |_| {
        // SAFETY: a live state and a writable size, by the contract.
        unsafe { fmu_state::size(state, size) }
    })
}

/// `fmi3SerializeFMUState`.
///
/// # Safety
/// `state` is a live state; `buffer` holds `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    c: Inst,
    state: *mut c_void,
    buffer: *mut u8,
    size: usize,
) -> Fmi3Status {
    with(c, Call::FmuState, "fmi3SerializeFMUState", |_| {
        // SAFETY: a live state and `size` writable bytes, by the contract.
        unsafe { fmu_state::serialize(state, buffer, size) }
    })
}

/// `fmi3DeserializeFMUState`: checks version and checksum.
///
/// # Safety
/// `buffer` holds `size` bytes; `state` points to a writable handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    c: Inst,
    buffer: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Fmi3Status {
    with(c, Call::FmuState, "fmi3DeserializeFMUState", |_| {
        // SAFETY: `size` readable bytes and one writable handle, by the contract.
        unsafe { fmu_state::deserialize(buffer, size, state, "FMUState") }
    })
}

/// `fmi3DoStep`: the internal steps of `h` (the last one shortened to fit) with the input
/// held; never returns early, never needs event handling.
///
/// # Safety
/// The four output pointers are writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    c: Inst,
    t: f64,
    h: f64,
    _no_set_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    with(c, Call::DoStep, "fmi3DoStep", |i| {
        // SAFETY: single writable elements by the contract (null checked before the step).
        let (event, terminate, early, last) = unsafe {
            (
                slice_mut(event_handling_needed, 1)
                    .ok_or_else(|| null_argument("eventHandlingNeeded"))?,
                slice_mut(terminate_simulation, 1)
                    .ok_or_else(|| null_argument("terminateSimulation"))?,
                slice_mut(early_return, 1).ok_or_else(|| null_argument("earlyReturn"))?,
                slice_mut(last_successful_time, 1)
                    .ok_or_else(|| null_argument("lastSuccessfulTime"))?,
            )
        };
        let r = i.do_step("fmi3DoStep", t, h);
        event[0] = false;
        early[0] = false;
        // A failed step (Discard: rolled back, the FMU cannot go on from it) or a refused one:
        // ask the importer to end the run at the last successful time.
        terminate[0] = r.is_err();
        last[0] = i.last_successful_time;
        r
    })
}

/// Exports an FMI 3 function this FMU does not support: it logs and returns Error.
macro_rules! unsupported {
    ($name:ident, $why:literal $(, $arg:ident : $ty:ty)*) => {
        #[doc = concat!("`", stringify!($name), "`: not supported (", $why, "); returns Error.")]
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(c: Inst $(, $arg: $ty)*) -> Fmi3Status {
            $(let _ = $arg;)*
            with(c, Call::Unsupported, stringify!($name), |_| Err(SlaveError::Unsupported($why)))
        }
    };
}

unsupported!(fmi3EnterEventMode, "hasEventMode is false");
unsupported!(fmi3GetNumberOfVariableDependencies, "no variable dependencies are provided", a: Vr, b: *mut usize);
unsupported!(fmi3GetVariableDependencies, "no variable dependencies are provided", a: Vr, b: *mut usize, d: *mut Vr, e: *mut usize, f: *mut fmi3DependencyKind, g: usize);
unsupported!(fmi3GetDirectionalDerivative, "providesDirectionalDerivatives is false", a: *const Vr, b: usize, d: *const Vr, e: usize, f: *const f64, g: usize, k: *mut f64, l: usize);
unsupported!(fmi3GetAdjointDerivative, "providesAdjointDerivatives is false", a: *const Vr, b: usize, d: *const Vr, e: usize, f: *const f64, g: usize, k: *mut f64, l: usize);
unsupported!(fmi3EnterConfigurationMode, "no structural parameters");
unsupported!(fmi3ExitConfigurationMode, "no structural parameters");
unsupported!(fmi3GetIntervalDecimal, "no clocks", a: *const Vr, b: usize, d: *mut f64, e: *mut fmi3IntervalQualifier);
unsupported!(fmi3GetIntervalFraction, "no clocks", a: *const Vr, b: usize, d: *mut u64, e: *mut u64, f: *mut fmi3IntervalQualifier);
unsupported!(fmi3GetShiftDecimal, "no clocks", a: *const Vr, b: usize, d: *mut f64);
unsupported!(fmi3GetShiftFraction, "no clocks", a: *const Vr, b: usize, d: *mut u64, e: *mut u64);
unsupported!(fmi3SetIntervalDecimal, "no clocks", a: *const Vr, b: usize, d: *const f64);
unsupported!(fmi3SetIntervalFraction, "no clocks", a: *const Vr, b: usize, d: *const u64, e: *const u64);
unsupported!(fmi3SetShiftDecimal, "no clocks", a: *const Vr, b: usize, d: *const f64);
unsupported!(fmi3SetShiftFraction, "no clocks", a: *const Vr, b: usize, d: *const u64, e: *const u64);
unsupported!(fmi3EvaluateDiscreteStates, "no event mode");
unsupported!(fmi3UpdateDiscreteStates, "no event mode", a: *mut bool, b: *mut bool, d: *mut bool, e: *mut bool, f: *mut bool, g: *mut f64);
unsupported!(
    fmi3EnterContinuousTimeMode,
    "co-simulation only, no model exchange"
);
unsupported!(fmi3CompletedIntegratorStep, "co-simulation only, no model exchange", a: bool, b: *mut bool, d: *mut bool);
unsupported!(fmi3SetTime, "co-simulation only, no model exchange", a: f64);
unsupported!(fmi3SetContinuousStates, "co-simulation only, no model exchange", a: *const f64, b: usize);
unsupported!(fmi3GetContinuousStateDerivatives, "co-simulation only, no model exchange", a: *mut f64, b: usize);
unsupported!(fmi3GetEventIndicators, "co-simulation only, no model exchange", a: *mut f64, b: usize);
unsupported!(fmi3GetContinuousStates, "co-simulation only, no model exchange", a: *mut f64, b: usize);
unsupported!(fmi3GetNominalsOfContinuousStates, "co-simulation only, no model exchange", a: *mut f64, b: usize);
unsupported!(fmi3GetNumberOfEventIndicators, "co-simulation only, no model exchange", a: *mut usize);
unsupported!(fmi3GetNumberOfContinuousStates, "co-simulation only, no model exchange", a: *mut usize);
unsupported!(
    fmi3EnterStepMode,
    "without event mode the FMU enters step mode at fmi3ExitInitializationMode"
);
unsupported!(fmi3ActivateModelPartition, "scheduled execution is not supported", a: Vr, b: f64);

/// `fmi3GetOutputDerivatives`: the outputs' time derivatives of `orders` at the current time
/// (the engine FMU: order 1; the driveline's maxOutputDerivativeOrder is 0: an Error).
///
/// # Safety
/// `vr` and `order` point to `nvr` elements, `value` to `nvalues` (or are null when empty).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    c: Inst,
    vr: *const Vr,
    nvr: usize,
    order: *const i32,
    value: *mut f64,
    nvalues: usize,
) -> Fmi3Status {
    with(c, Call::GetValues, "fmi3GetOutputDerivatives", |i| {
        // SAFETY: `nvr` elements by the contract.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_argument("valueReferences"))?;
        // SAFETY: `nvr` elements by the contract.
        let orders = unsafe { slice(order, nvr) }.ok_or_else(|| null_argument("orders"))?;
        // SAFETY: `nvalues` writable elements by the contract.
        let out = unsafe { slice_mut(value, nvalues) }.ok_or_else(|| null_argument("values"))?;
        i.slave.get_output_derivatives(vrs, orders, out)?;
        Ok(Status::Ok)
    })
}

/// Every export has the type that the standard's header gives it (`fmi3FunctionTypes.h`, as
/// fmi-sys binds it): a signature that departs from the standard does not compile.
#[cfg(feature = "standard-headers")]
const _: () = {
    use super::headers::*;
    let _: fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
    let _: fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
    let _: fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
    let _: fmi3DoStepTYPE = Some(fmi3DoStep);
    let _: fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
    let _: fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
    let _: fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
    let _: fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
    let _: fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
    let _: fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
    let _: fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
    let _: fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
    let _: fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
    let _: fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
    let _: fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
    let _: fmi3GetBinaryTYPE = Some(fmi3GetBinary);
    let _: fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
    let _: fmi3GetClockTYPE = Some(fmi3GetClock);
    let _: fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
    let _: fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
    let _: fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
    let _: fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
    let _: fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
    let _: fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
    let _: fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
    let _: fmi3GetInt16TYPE = Some(fmi3GetInt16);
    let _: fmi3GetInt32TYPE = Some(fmi3GetInt32);
    let _: fmi3GetInt64TYPE = Some(fmi3GetInt64);
    let _: fmi3GetInt8TYPE = Some(fmi3GetInt8);
    let _: fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
    let _: fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
    let _: fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
    let _: fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
    let _: fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
    let _: fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
    let _: fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
    let _: fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
    let _: fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
    let _: fmi3GetStringTYPE = Some(fmi3GetString);
    let _: fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
    let _: fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
    let _: fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
    let _: fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
    let _: fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
    let _: fmi3GetVersionTYPE = Some(fmi3GetVersion);
    let _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
    let _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
    let _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
    let _: fmi3ResetTYPE = Some(fmi3Reset);
    let _: fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
    let _: fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
    let _: fmi3SetBinaryTYPE = Some(fmi3SetBinary);
    let _: fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
    let _: fmi3SetClockTYPE = Some(fmi3SetClock);
    let _: fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
    let _: fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
    let _: fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
    let _: fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
    let _: fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
    let _: fmi3SetInt16TYPE = Some(fmi3SetInt16);
    let _: fmi3SetInt32TYPE = Some(fmi3SetInt32);
    let _: fmi3SetInt64TYPE = Some(fmi3SetInt64);
    let _: fmi3SetInt8TYPE = Some(fmi3SetInt8);
    let _: fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
    let _: fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
    let _: fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
    let _: fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
    let _: fmi3SetStringTYPE = Some(fmi3SetString);
    let _: fmi3SetTimeTYPE = Some(fmi3SetTime);
    let _: fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
    let _: fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
    let _: fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
    let _: fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
    let _: fmi3TerminateTYPE = Some(fmi3Terminate);
    let _: fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
};
