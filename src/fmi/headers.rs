//! The C types of the FMI 2.0 and 3.0 headers that the exported functions take and return.
//!
//! With the feature `standard-headers` they are fmi-sys's bindings of the standard's own
//! headers (`fmi2FunctionTypes.h`, `fmi3FunctionTypes.h`), and every export is checked against
//! the function type the header declares for it: a signature that departs from the standard
//! does not compile. fmi-sys generates its bindings with bindgen, which needs libclang, so an
//! FMU builds without that feature on the types below, which say the same as the headers; the
//! tests build with it, and then each of these types is checked to be fmi-sys's (the aliases
//! the same type, the structures the same fields of the same types at the same offsets).

#[cfg(feature = "standard-headers")]
pub use fmi_sys::{fmi2::*, fmi3::*};

#[cfg(not(feature = "standard-headers"))]
pub use self::mirror::*;

#[allow(non_camel_case_types, non_snake_case)]
#[cfg_attr(feature = "standard-headers", allow(dead_code))]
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

/// The written-out types are the headers' (see the module's text).
#[cfg(feature = "standard-headers")]
const _: () = {
    use fmi_sys::{fmi2 as h2, fmi3 as h3};
    use mirror as m;
    use std::mem::{align_of, offset_of, size_of};
    let _: fn(m::fmi2Component) -> h2::fmi2Component = |x| x;
    let _: fn(m::fmi2ComponentEnvironment) -> h2::fmi2ComponentEnvironment = |x| x;
    let _: fn(m::fmi2ValueReference) -> h2::fmi2ValueReference = |x| x;
    let _: fn(m::fmi2Integer) -> h2::fmi2Integer = |x| x;
    let _: fn(m::fmi2Boolean) -> h2::fmi2Boolean = |x| x;
    let _: fn(m::fmi2String) -> h2::fmi2String = |x| x;
    let _: fn(m::fmi2Status) -> h2::fmi2Status = |x| x;
    let _: fn(m::fmi2Type) -> h2::fmi2Type = |x| x;
    let _: fn(m::fmi2StatusKind) -> h2::fmi2StatusKind = |x| x;
    let _: fn(m::fmi2CallbackLogger) -> h2::fmi2CallbackLogger = |x| x;
    let _: fn(m::fmi3Instance) -> h3::fmi3Instance = |x| x;
    let _: fn(m::fmi3InstanceEnvironment) -> h3::fmi3InstanceEnvironment = |x| x;
    let _: fn(m::fmi3ValueReference) -> h3::fmi3ValueReference = |x| x;
    let _: fn(m::fmi3String) -> h3::fmi3String = |x| x;
    let _: fn(m::fmi3Status) -> h3::fmi3Status = |x| x;
    let _: fn(m::fmi3DependencyKind) -> h3::fmi3DependencyKind = |x| x;
    let _: fn(m::fmi3IntervalQualifier) -> h3::fmi3IntervalQualifier = |x| x;
    let _: fn(m::fmi3LogMessageCallback) -> h3::fmi3LogMessageCallback = |x| x;
    let _: fn(m::fmi3ClockUpdateCallback) -> h3::fmi3ClockUpdateCallback = |x| x;
    let _: fn(m::fmi3IntermediateUpdateCallback) -> h3::fmi3IntermediateUpdateCallback = |x| x;
    let _: fn(m::fmi3LockPreemptionCallback) -> h3::fmi3LockPreemptionCallback = |x| x;
    let _: fn(m::fmi3UnlockPreemptionCallback) -> h3::fmi3UnlockPreemptionCallback = |x| x;
    // The structures: each field's type, its offset, and the whole size and alignment.
    macro_rules! same_struct {
        ($ours:ty, $theirs:ty; $($field:ident),+) => {
            assert!(size_of::<$ours>() == size_of::<$theirs>());
            assert!(align_of::<$ours>() == align_of::<$theirs>());
            $(
                assert!(offset_of!($ours, $field) == offset_of!($theirs, $field));
                let _ = |a: &$ours, b: &mut $theirs| b.$field = a.$field;
            )+
        };
    }
    same_struct!(m::fmi2CallbackFunctions, h2::fmi2CallbackFunctions;
        logger, allocateMemory, freeMemory, stepFinished, componentEnvironment);
    same_struct!(m::fmi2EventInfo, h2::fmi2EventInfo;
        newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged, nextEventTimeDefined, nextEventTime);
};
