//! The C types of the FMI 2.0 and 3.0 headers that the exported functions take and return.
//!
//! With the feature `standard-headers` they are fmi-sys's bindings of the standard's own
//! headers (`fmi2FunctionTypes.h`, `fmi3FunctionTypes.h`), and every export is checked against
//! the function type the header declares for it: a signature that departs from the standard
//! does not compile. fmi-sys generates its bindings with bindgen, which needs libclang, so an
//! FMU builds without that feature on the types below, which say the same as the headers; the
//! tests build with it, which checks that they do.

#[cfg(feature = "standard-headers")]
pub use fmi_sys::{fmi2::*, fmi3::*};

#[cfg(not(feature = "standard-headers"))]
pub use self::mirror::*;

#[cfg(not(feature = "standard-headers"))]
#[allow(non_camel_case_types, non_snake_case)]
mod mirror {
    use std::ffi::{c_char, c_int, c_uint, c_void};

    /// `fmi2Component`.
    pub type fmi2Component = *mut c_void;
    /// `fmi2ComponentEnvironment`.
    pub type fmi2ComponentEnvironment = *mut c_void;
    /// `fmi2ValueReference`.
    pub type fmi2ValueReference = c_uint;
    /// `fmi2Integer`.
    pub type fmi2Integer = c_int;
    /// `fmi2Boolean`.
    pub type fmi2Boolean = c_int;
    /// `fmi2String`.
    pub type fmi2String = *const c_char;
    /// `fmi2Status` (an enum).
    pub type fmi2Status = c_uint;
    /// `fmi2Type` (an enum).
    pub type fmi2Type = c_uint;
    /// `fmi2StatusKind` (an enum).
    pub type fmi2StatusKind = c_uint;
    /// `fmi2CallbackLogger`.
    pub type fmi2CallbackLogger = Option<
        unsafe extern "C" fn(
            fmi2ComponentEnvironment,
            fmi2String,
            fmi2Status,
            fmi2String,
            fmi2String,
            ...
        ),
    >;

    /// `fmi2CallbackFunctions`.
    #[repr(C)]
    pub struct fmi2CallbackFunctions {
        /// The importer's logger.
        pub logger: fmi2CallbackLogger,
        /// `allocateMemory`.
        pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
        /// `freeMemory`.
        pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
        /// `stepFinished`.
        pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
        /// Passed back to the logger.
        pub componentEnvironment: fmi2ComponentEnvironment,
    }

    /// `fmi2EventInfo` (model exchange, which this FMU does not offer).
    #[repr(C)]
    pub struct fmi2EventInfo {
        /// `newDiscreteStatesNeeded`.
        pub newDiscreteStatesNeeded: fmi2Boolean,
        /// `terminateSimulation`.
        pub terminateSimulation: fmi2Boolean,
        /// `nominalsOfContinuousStatesChanged`.
        pub nominalsOfContinuousStatesChanged: fmi2Boolean,
        /// `valuesOfContinuousStatesChanged`.
        pub valuesOfContinuousStatesChanged: fmi2Boolean,
        /// `nextEventTimeDefined`.
        pub nextEventTimeDefined: fmi2Boolean,
        /// `nextEventTime`.
        pub nextEventTime: f64,
    }

    /// `fmi3Instance`.
    pub type fmi3Instance = *mut c_void;
    /// `fmi3InstanceEnvironment`.
    pub type fmi3InstanceEnvironment = *mut c_void;
    /// `fmi3ValueReference`.
    pub type fmi3ValueReference = u32;
    /// `fmi3String`.
    pub type fmi3String = *const c_char;
    /// `fmi3Status` (an enum).
    pub type fmi3Status = c_uint;
    /// `fmi3DependencyKind` (an enum).
    pub type fmi3DependencyKind = c_uint;
    /// `fmi3IntervalQualifier` (an enum).
    pub type fmi3IntervalQualifier = c_uint;
    /// `fmi3LogMessageCallback`.
    pub type fmi3LogMessageCallback =
        Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
    /// `fmi3ClockUpdateCallback`.
    pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
    /// `fmi3IntermediateUpdateCallback`.
    pub type fmi3IntermediateUpdateCallback = Option<
        unsafe extern "C" fn(
            fmi3InstanceEnvironment,
            f64,
            bool,
            bool,
            bool,
            bool,
            *mut bool,
            *mut f64,
        ),
    >;
    /// `fmi3LockPreemptionCallback`.
    pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
    /// `fmi3UnlockPreemptionCallback`.
    pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;
}
