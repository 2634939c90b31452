//! The FMI layer: a version-neutral co-simulation [`slave`] over the transient engine, the
//! [`variables`] table, and thin FMI 2.0 and FMI 3.0 C-ABI layers (`fmi2`, `fmi3`) exported
//! from the `cdylib`. This module tree is the only place of the crate with `unsafe`.
//!
//! Call flow (like the Reference-FMUs): an exported `fmi2DoStep`/`fmi3DoStep` calls `guard`
//! with the value of the one allowed-state table (`Call::allowed`); the guard checks the
//! instance pointer, the state, runs the body under `catch_unwind`, maps a [`SlaveError`] to a
//! [`Status`] through [`SlaveError::status`] (the one mapping), logs it through the importer's
//! callback and escalates the instance state (Error -> `ERROR`, a panic -> Fatal). The body
//! converts the C arguments and calls [`slave::Slave`], which owns the model, the parameter
//! values and the [`crate::transient::Simulator`]. No global mutable state: everything lives
//! in the boxed `Instance` the importer holds.

pub mod engine_unit;
mod fmi2;
mod fmi3;
pub mod headers;
pub mod slave;
pub mod unit;
pub mod variables;
pub mod vehicle_unit;

use crate::engine::Engine;
use crate::io::{EngineFile, VehicleFile};
use crate::model::Model;
use crate::snapshot::fnv1a64;
use engine_unit::EngineUnit;
use slave::Slave;
use std::ffi::{CString, c_char, c_void};
use std::path::{Path, PathBuf};
use unit::{SlaveError, SlaveState, Status, Unit};
use variables::VariableTable;
use vehicle_unit::VehicleUnit;

/// The model identifier: the name of the shared library and of the FMI archive.
pub const MODEL_IDENTIFIER: &str = "Driveline";

/// The log categories (`LogCategories` of the model description) and their descriptions,
/// indexed by the [`Status`] of the messages they carry (OK: debug messages).
pub const LOG_CATEGORIES: [(&str, &str); 5] = [
    ("logAll", "Debug messages"),
    ("logStatusWarning", "Warnings"),
    ("logStatusDiscard", "Steps that could not be completed"),
    (
        "logStatusError",
        "Errors: bad input, wrong call sequence, invalid parameters",
    ),
    ("logStatusFatal", "Internal errors"),
];

/// File names of the model inside the FMU's `resources/` folder, tried in order.
pub const RESOURCE_MODEL_FILES: [&str; 2] = ["model.toml", "model.json"];

/// File names of the engine model (`engine-model/1`) inside `resources/`, tried in order: an
/// FMU whose resources hold one carries the engine inside (the `throttle` input).
pub const RESOURCE_ENGINE_FILES: [&str; 2] = ["engine.toml", "engine.json"];

/// File name of the vehicle model (`vehicle-model/1`) inside `resources/`: an FMU whose
/// resources hold it is the vehicle FMU.
pub const RESOURCE_VEHICLE_FILE: &str = "vehicle.toml";

/// The text the instantiation token hashes beside the variable table: the model file's, and
/// the engine file's when the FMU carries one.
pub fn resource_text(model_text: &str, engine_text: Option<&str>) -> String {
    match engine_text {
        Some(engine) => format!("{model_text}\0{engine}"),
        None => model_text.to_string(),
    }
}

/// The FMI 2 GUID / FMI 3 instantiation token of a model: a hash of the variable table and the
/// resource files' text ([`resource_text`]), so that a binary rejects resources that do not
/// match its description.
pub fn instantiation_token(resource_text: &str, table: &VariableTable) -> String {
    let mut data = table.fingerprint().into_bytes();
    data.push(0);
    data.extend_from_slice(resource_text.as_bytes());
    let a = fnv1a64(&data, 0xcbf2_9ce4_8422_2325);
    let b = fnv1a64(&data, 0x6c62_272e_07bb_0142);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// What an FMU's resources folder holds.
pub enum Resources {
    /// A driveline model (`model.toml`), with the engine model inside when the folder holds
    /// an engine file too.
    Driveline {
        /// The driveline model.
        model: Model,
        /// The engine model inside (boxed: its pressure curves are large).
        engine: Option<Box<Engine>>,
        /// [`resource_text`] of the files.
        text: String,
    },
    /// An engine model alone (`engine.toml`): the engine FMU.
    Engine {
        /// The engine file's table.
        table: toml::Table,
        /// Its name for messages.
        file: String,
        /// [`resource_text`] of the file.
        text: String,
    },
    /// A vehicle model (`vehicle.toml`): the vehicle FMU.
    Vehicle {
        /// The vehicle file's table.
        table: toml::Table,
        /// Its name for messages.
        file: String,
        /// [`resource_text`] of the file.
        text: String,
    },
}

/// The first of `names` that is a file in `dir`, with its text.
fn resource_file(
    dir: &Path,
    names: [&'static str; 2],
) -> Result<Option<(&'static str, String)>, String> {
    for name in names {
        let path = dir.join(name);
        if path.is_file() {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            return Ok(Some((name, text)));
        }
    }
    Ok(None)
}

/// Loads the model, and the engine model when there is one, from an unpacked FMU's resources
/// folder.
pub fn load_resources(dir: &Path) -> Result<Resources, String> {
    let vehicle = dir.join(RESOURCE_VEHICLE_FILE);
    if vehicle.is_file() {
        let text = std::fs::read_to_string(&vehicle)
            .map_err(|e| format!("cannot read {}: {e}", vehicle.display()))?;
        let file = format!("resources/{RESOURCE_VEHICLE_FILE}");
        let table = VehicleFile::table(&text, &file).map_err(|e| e.to_string())?;
        return Ok(Resources::Vehicle {
            table,
            file,
            text: resource_text(&text, None),
        });
    }
    let engine_file = resource_file(dir, RESOURCE_ENGINE_FILES)?;
    let Some((name, model_text)) = resource_file(dir, RESOURCE_MODEL_FILES)? else {
        let Some((name, text)) = engine_file else {
            return Err(format!(
                "no model file ({}) and no engine file ({}) in the resources folder {}",
                RESOURCE_MODEL_FILES.join(" or "),
                RESOURCE_ENGINE_FILES.join(" or "),
                dir.display()
            ));
        };
        let file = format!("resources/{name}");
        let table =
            EngineFile::table(&text, name.ends_with(".json"), &file).map_err(|e| e.to_string())?;
        return Ok(Resources::Engine {
            table,
            file,
            text: resource_text(&text, None),
        });
    };
    let file = format!("resources/{name}");
    let model = if name.ends_with(".json") {
        Model::from_json_str(&model_text, &file)
    } else {
        Model::from_toml_str(&model_text, &file)
    }
    .map_err(|e| e.to_string())?;
    if let (Some(named), None) = (&model.engine, &engine_file) {
        return Err(format!(
            "model '{}' names the engine '{named}', but the resources folder {} holds no {}",
            model.name,
            dir.display(),
            RESOURCE_ENGINE_FILES.join(" or ")
        ));
    }
    let engine = match &engine_file {
        Some((name, _)) => Some(Box::new(Engine::new(
            EngineFile::from_path(&dir.join(name)).map_err(|e| e.to_string())?,
        ))),
        None => None,
    };
    let text = resource_text(&model_text, engine_file.as_ref().map(|(_, t)| t.as_str()));
    Ok(Resources::Driveline {
        model,
        engine,
        text,
    })
}

/// The local path of an FMI 2 `fmuResourceLocation` URI (`file:///...`, `file:/...` or
/// `file://localhost/...`, percent-encoded, with or without a trailing slash).
pub fn path_from_file_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let rest = if let Some(r) = rest.strip_prefix("//") {
        // authority: empty or localhost
        let r = r.strip_prefix("localhost").unwrap_or(r);
        if !r.starts_with('/') {
            return None;
        }
        r
    } else {
        rest
    };
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}

/// The FMI states of an instance (the standard's state machine, common to FMI 2 and 3 here).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Phase {
    /// After instantiate or reset.
    Instantiated,
    /// Between enter and exit initialization mode.
    Initialization,
    /// Ready for a step (FMI 3 step mode).
    StepComplete,
    /// A step returned Discard.
    StepFailed,
    /// After terminate.
    Terminated,
    /// A call returned Error: only getters, reset, state restore and free remain.
    Error,
    /// A panic was caught: only free remains.
    Fatal,
}

impl Phase {
    const ALL: [Phase; 7] = [
        Phase::Instantiated,
        Phase::Initialization,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::Terminated,
        Phase::Error,
        Phase::Fatal,
    ];

    /// The phase's bit in a [`Phases`] set, and its number in a saved state.
    const fn bit(self) -> u32 {
        1 << self as u32
    }

    /// The phase of a saved state's number (none for 0 or a foreign number).
    fn from_number(number: u32) -> Option<Phase> {
        Phase::ALL.into_iter().find(|p| p.bit() == number)
    }

    /// Name of a state for messages.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::Initialization => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::StepFailed => "StepFailed",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }
}

/// A set of phases: the states a call is allowed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Phases(u32);

impl Phases {
    /// Every state but Fatal.
    const ANY: Phases = Phases(Phases::of(&Phase::ALL).0 & !Phase::Fatal.bit());

    const fn of(phases: &[Phase]) -> Phases {
        let mut bits = 0;
        let mut k = 0;
        while k < phases.len() {
            bits |= phases[k].bit();
            k += 1;
        }
        Phases(bits)
    }

    /// Whether `phase` is in the set.
    pub(crate) fn contains(self, phase: Phase) -> bool {
        self.0 & phase.bit() != 0
    }
}

/// The kinds of FMI calls, for the allowed-state table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues,
    SetValues,
    FmuState,
    DoStep,
    GetStatus,
    /// A function of the standard this FMU does not support (always an error, logged).
    Unsupported,
}

impl Call {
    /// The one allowed-state table.
    pub(crate) fn allowed(self) -> Phases {
        use Phase::*;
        match self {
            Call::SetDebugLogging | Call::Reset | Call::FmuState | Call::Unsupported => Phases::ANY,
            Call::SetupExperiment | Call::EnterInitializationMode => Phases::of(&[Instantiated]),
            Call::ExitInitializationMode => Phases::of(&[Initialization]),
            Call::Terminate => Phases::of(&[StepComplete, StepFailed]),
            Call::GetValues => {
                Phases::of(&[Initialization, StepComplete, StepFailed, Terminated, Error])
            }
            Call::SetValues => Phases::of(&[Instantiated, Initialization, StepComplete]),
            Call::DoStep => Phases::of(&[StepComplete]),
            Call::GetStatus => Phases::of(&[StepComplete, StepFailed, Terminated]),
        }
    }
}

/// The importer's logging callback and environment, copied at instantiation.
pub(crate) enum Logger {
    Fmi2(headers::fmi2CallbackLogger, *mut c_void),
    Fmi3(headers::fmi3LogMessageCallback, *mut c_void),
}

/// One FMU instance: the pointer the importer holds.
pub(crate) struct Instance {
    name: CString,
    logger: Logger,
    logging_on: bool,
    /// The log categories enabled, by [`LOG_CATEGORIES`] index (all at instantiation).
    categories: [bool; 5],
    pub(crate) phase: Phase,
    pub(crate) slave: Box<dyn Unit>,
    /// Time of the last completed internal step (FMI 2 `fmi2LastSuccessfulTime`).
    pub(crate) last_successful_time: f64,
}

/// Turns text into a C string, replacing interior NULs.
fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("NULs replaced")
}

impl Instance {
    pub(crate) fn new(
        name: &str,
        logger: Logger,
        logging_on: bool,
        slave: Box<dyn Unit>,
    ) -> Instance {
        Instance {
            name: c_string(name),
            logger,
            logging_on,
            categories: [true; 5],
            phase: Phase::Instantiated,
            slave,
            last_successful_time: 0.0,
        }
    }

    /// Sends a message to the importer's logger when its category is enabled. FMI 2: statuses
    /// Warning and worse also with debug logging off, OK only when it is on. FMI 3: nothing
    /// when logging is off ("any logging is disabled and the logMessage callback function is
    /// not called").
    pub(crate) fn log(&self, status: Status, message: &str) {
        let fmi3 = matches!(self.logger, Logger::Fmi3(..));
        if !self.categories[status as usize] || (!self.logging_on && (status == Status::Ok || fmi3))
        {
            return;
        }
        send_log(&self.logger, &self.name, status, message);
    }

    /// The body of `fmi2ExitInitializationMode` / `fmi3ExitInitializationMode`: builds and
    /// initializes the engine, enters step mode, and logs the slave's remarks, each with its
    /// status; the call returns the worst of them (Warning for a warning; information is
    /// logged with OK, debug logging on, and the call returns OK: strict importers, which
    /// refuse an FMU whose initialization returns anything but OK, run it).
    pub(crate) fn exit_initialization(
        &mut self,
        function: &'static str,
    ) -> Result<Status, SlaveError> {
        let remarks = self.slave.exit_initialization()?;
        self.last_successful_time = self.slave.time();
        self.phase = Phase::StepComplete;
        let mut status = Status::Ok;
        for (s, message) in &remarks {
            self.log(*s, &format!("{function}: {message}"));
            status = status.max(*s);
        }
        Ok(status)
    }

    /// The body of `fmi2DoStep` / `fmi3DoStep`: the slave's step, then each warning it raised
    /// logged with status Warning (the step itself returns OK: it advanced as asked).
    pub(crate) fn do_step(
        &mut self,
        function: &'static str,
        t: f64,
        h: f64,
    ) -> Result<Status, SlaveError> {
        let r = self.slave.do_step(t, h);
        self.last_successful_time = self.slave.time();
        for message in self.slave.take_warnings() {
            self.log(Status::Warning, &format!("{function}: {message}"));
        }
        r.map(|()| Status::Ok)
    }

    /// `fmi2SetDebugLogging` / `fmi3SetDebugLogging` with the category names: none, logging
    /// on or off with every category enabled; on with names, only those categories enabled,
    /// except that errors (Error, Fatal) stay logged unless their own category was switched
    /// off; off with names, those disabled and the others kept. An unknown name changes
    /// nothing and is an error naming it and the known ones.
    pub(crate) fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Result<(), SlaveError> {
        let mut listed = [false; 5];
        for name in names {
            let Some(k) = LOG_CATEGORIES.iter().position(|(c, _)| c == name) else {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
                return Err(SlaveError::BadArgument(format!(
                    "unknown log category '{name}' (this FMU has {})",
                    known.join(", ")
                )));
            };
            listed[k] = true;
        }
        if names.is_empty() {
            self.logging_on = on;
            self.categories = [true; 5];
        } else if on {
            self.logging_on = true;
            let errors = [Status::Error as usize, Status::Fatal as usize];
            for (k, (enabled, listed)) in self.categories.iter_mut().zip(listed).enumerate() {
                *enabled = listed || (errors.contains(&k) && *enabled);
            }
        } else {
            for (enabled, listed) in self.categories.iter_mut().zip(listed) {
                *enabled &= !listed;
            }
        }
        Ok(())
    }
}

/// The category names of a `SetDebugLogging` call (`n` C strings at `categories`).
///
/// # Safety
/// `categories` is null or points to `n` pointers, each null or a NUL-terminated string.
pub(crate) unsafe fn category_names<'a>(
    n: usize,
    categories: *const *const c_char,
) -> Result<Vec<&'a str>, SlaveError> {
    // SAFETY: `n` pointers by the contract.
    let pointers = unsafe { slice(categories, n) }.ok_or_else(|| null_argument("categories"))?;
    pointers
        .iter()
        .enumerate()
        .map(|(k, &p)| {
            // SAFETY: null or NUL-terminated by the contract.
            unsafe { c_str(p) }.ok_or_else(|| {
                SlaveError::BadArgument(format!("categories[{k}] is null or not UTF-8"))
            })
        })
        .collect()
}

/// Calls the importer's logger with a category derived from the status.
pub(crate) fn send_log(logger: &Logger, name: &CString, status: Status, message: &str) {
    let category = c_string(LOG_CATEGORIES[status as usize].0);
    match *logger {
        Logger::Fmi2(Some(cb), env) => {
            // The message goes through printf-style formatting: escape '%'.
            let msg = c_string(&message.replace('%', "%%"));
            // SAFETY: `cb` is the importer's fmi2CallbackLogger; every pointer argument is a
            // NUL-terminated string alive for the call, no variadic arguments are passed and the
            // message contains no conversion specifier.
            unsafe {
                cb(
                    env,
                    name.as_ptr(),
                    status as headers::fmi2Status,
                    category.as_ptr(),
                    msg.as_ptr(),
                )
            }
        }
        Logger::Fmi3(Some(cb), env) => {
            let msg = c_string(message);
            // SAFETY: `cb` is the importer's fmi3LogMessageCallback; the strings are
            // NUL-terminated and alive for the call.
            unsafe {
                cb(
                    env,
                    status as headers::fmi3Status,
                    category.as_ptr(),
                    msg.as_ptr(),
                )
            }
        }
        _ => {}
    }
}

/// Logs an instantiation failure (before an instance exists).
pub(crate) fn log_without_instance(logger: &Logger, name: &str, message: &str) {
    send_log(logger, &c_string(name), Status::Error, message);
}

/// Text of a caught panic.
fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// The guard at the top of every exported function that takes an instance: null check, state
/// check against [`Call::allowed`], `catch_unwind` (a panic becomes Fatal plus a log message),
/// the error-to-status mapping, logging and state escalation.
///
/// # Safety
/// `ptr` must be null or a pointer returned by this library's instantiate function and not
/// yet freed, and not used concurrently from another thread (the FMI rules).
pub(crate) unsafe fn guard(
    ptr: *mut c_void,
    call: Call,
    function: &'static str,
    body: impl FnOnce(&mut Instance) -> Result<Status, SlaveError>,
) -> Status {
    if ptr.is_null() {
        return Status::Error;
    }
    // SAFETY: by the function's contract `ptr` is a live `Box<Instance>` owned by the importer,
    // used by one thread at a time.
    let inst = unsafe { &mut *(ptr as *mut Instance) };
    if !call.allowed().contains(inst.phase) {
        let msg = format!(
            "{function}: illegal call sequence: the instance is in state {}",
            inst.phase.name()
        );
        inst.log(Status::Error, &msg);
        return Status::Error;
    }
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| body(&mut *inst)));
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
            let status = e.status();
            inst.log(status, &format!("{function}: {e}"));
            match status {
                Status::Discard if call == Call::DoStep => inst.phase = Phase::StepFailed,
                Status::Error | Status::Fatal => inst.phase = Phase::Error,
                _ => {}
            }
            status
        }
        Err(p) => {
            inst.phase = Phase::Fatal;
            let msg = format!("{function}: internal error (panic): {}", panic_message(&*p));
            inst.log(Status::Fatal, &msg);
            Status::Fatal
        }
    }
}

/// Reads a C array of `n` elements; `None` when it is null with `n > 0`.
///
/// # Safety
/// A non-null `ptr` must point to `n` valid elements.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if ptr.is_null() {
        return None;
    }
    // SAFETY: non-null and `n` elements by the contract.
    Some(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// Mutable counterpart of [`slice`].
///
/// # Safety
/// A non-null `ptr` must point to `n` valid, writable elements not aliased elsewhere.
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if ptr.is_null() {
        return None;
    }
    // SAFETY: non-null, `n` writable elements by the contract.
    Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The error for a null array argument.
pub(crate) fn null_argument(name: &'static str) -> SlaveError {
    SlaveError::NullArgument(name)
}

/// A boxed FMU state handed to the importer; the magic detects foreign pointers.
pub(crate) struct FmuStateBox {
    magic: u64,
    pub(crate) state: SlaveState,
}

const FMU_STATE_MAGIC: u64 = 0x444c_464d_5553_5441;

impl FmuStateBox {
    pub(crate) fn into_raw(state: SlaveState) -> *mut c_void {
        Box::into_raw(Box::new(FmuStateBox {
            magic: FMU_STATE_MAGIC,
            state,
        })) as *mut c_void
    }

    /// # Safety
    /// `ptr` must be null or a pointer from [`FmuStateBox::into_raw`] not yet freed.
    pub(crate) unsafe fn get<'a>(ptr: *mut c_void) -> Result<&'a mut FmuStateBox, SlaveError> {
        if ptr.is_null() {
            return Err(null_argument("FMUstate"));
        }
        // SAFETY: by the contract, a live box from `into_raw`.
        let b = unsafe { &mut *(ptr as *mut FmuStateBox) };
        if b.magic != FMU_STATE_MAGIC {
            return Err(SlaveError::BadState("not an FMU state of this FMU".into()));
        }
        Ok(b)
    }

    /// # Safety
    /// As [`FmuStateBox::get`]; the pointer must not be used afterwards.
    pub(crate) unsafe fn free(ptr: *mut c_void) -> Result<(), SlaveError> {
        // SAFETY: checked by `get` under the same contract.
        unsafe { Self::get(ptr)? };
        // SAFETY: a live box from `into_raw`, ownership returns here exactly once.
        drop(unsafe { Box::from_raw(ptr as *mut FmuStateBox) });
        Ok(())
    }
}

/// The FMU-state functions of both standards (get, set, free, serialized size, serialize,
/// deserialize), on raw arguments; the fmi2 and fmi3 layers only name them. `handle_name` is
/// the standard's spelling of the handle argument for messages (`FMUstate`, `FMUState`).
pub(crate) mod fmu_state {
    use super::SlaveState;
    use super::unit::{SlaveError, Status};
    use super::{FmuStateBox, Instance, Phase, null_argument, slice, slice_mut};
    use std::ffi::c_void;

    /// Stores a snapshot in `*handle`: a new state when it is null, else overwrites it.
    ///
    /// # Safety
    /// `handle` is null or one writable handle that is null or a live state of this FMU.
    pub(crate) unsafe fn get(
        i: &mut Instance,
        handle: *mut *mut c_void,
        handle_name: &'static str,
    ) -> Result<Status, SlaveError> {
        // SAFETY: a single writable handle by the contract.
        let handle = unsafe { slice_mut(handle, 1) }.ok_or_else(|| null_argument(handle_name))?;
        store(handle, i.slave.snapshot().with_mode(i.phase.bit()))
    }

    /// The phase a restored state puts the instance in: the one it was captured in (as the
    /// Reference FMUs do: a state taken in initialization mode restores into it), except Error
    /// (restoring a state is the way out of it) and states whose recorded phase does not fit
    /// whether they had left initialization: then StepComplete when they had, else
    /// Instantiated.
    fn restored_phase(recorded: u32, initialized: bool) -> Phase {
        use Phase::*;
        match Phase::from_number(recorded) {
            Some(p @ (Instantiated | Initialization)) if !initialized => p,
            Some(p @ (StepComplete | StepFailed | Terminated)) if initialized => p,
            _ if initialized => StepComplete,
            _ => Instantiated,
        }
    }

    /// Restores a state and the phase that goes with it.
    ///
    /// # Safety
    /// `state` is null or a live state of this FMU.
    pub(crate) unsafe fn set(i: &mut Instance, state: *mut c_void) -> Result<Status, SlaveError> {
        // SAFETY: a live state by the contract (magic-checked).
        let s = unsafe { FmuStateBox::get(state) }?;
        i.slave.restore(&s.state)?;
        i.phase = restored_phase(s.state.mode(), i.slave.is_initialized());
        i.last_successful_time = i.slave.time();
        Ok(Status::Ok)
    }

    /// Frees `*handle` (nothing for a null handle or state) and nulls it.
    ///
    /// # Safety
    /// `handle` is null or one writable handle that is null or a live state of this FMU.
    pub(crate) unsafe fn free(handle: *mut *mut c_void) -> Result<Status, SlaveError> {
        // SAFETY: a single writable handle by the contract.
        let Some(handle) = (unsafe { slice_mut(handle, 1) }) else {
            return Ok(Status::Ok);
        };
        if !handle[0].is_null() {
            // SAFETY: a live state, not used after this call.
            unsafe { FmuStateBox::free(handle[0]) }?;
            handle[0] = std::ptr::null_mut();
        }
        Ok(Status::Ok)
    }

    /// Writes the serialized size of a state to `*size`.
    ///
    /// # Safety
    /// `state` is null or a live state of this FMU; `size` is null or writable.
    pub(crate) unsafe fn size(state: *mut c_void, size: *mut usize) -> Result<Status, SlaveError> {
        // SAFETY: a live state by the contract.
        let s = unsafe { FmuStateBox::get(state) }?;
        // SAFETY: one writable element.
        let out = unsafe { slice_mut(size, 1) }.ok_or_else(|| null_argument("size"))?;
        out[0] = s.state.to_bytes().len();
        Ok(Status::Ok)
    }

    /// Writes the bytes of a state into `buffer`, which must have exactly their length.
    ///
    /// # Safety
    /// `state` is null or a live state of this FMU; `buffer` is null or `size` writable bytes.
    pub(crate) unsafe fn serialize(
        state: *mut c_void,
        buffer: *mut u8,
        size: usize,
    ) -> Result<Status, SlaveError> {
        // SAFETY: a live state by the contract.
        let bytes = unsafe { FmuStateBox::get(state) }?.state.to_bytes();
        if bytes.len() != size {
            return Err(SlaveError::BadArgument(format!(
                "size = {size}, the serialized state has {} bytes",
                bytes.len()
            )));
        }
        // SAFETY: `size` writable bytes by the contract.
        let out =
            unsafe { slice_mut(buffer, size) }.ok_or_else(|| null_argument("serializedState"))?;
        out.copy_from_slice(&bytes);
        Ok(Status::Ok)
    }

    /// Reads a state from `size` bytes (version and checksum checked) into `*handle`.
    ///
    /// # Safety
    /// `buffer` is null or `size` readable bytes; `handle` as for [`get`].
    pub(crate) unsafe fn deserialize(
        buffer: *const u8,
        size: usize,
        handle: *mut *mut c_void,
        handle_name: &'static str,
    ) -> Result<Status, SlaveError> {
        // SAFETY: `size` bytes by the contract.
        let bytes =
            unsafe { slice(buffer, size) }.ok_or_else(|| null_argument("serializedState"))?;
        // SAFETY: one writable handle.
        let handle = unsafe { slice_mut(handle, 1) }.ok_or_else(|| null_argument(handle_name))?;
        store(handle, SlaveState::from_bytes(bytes)?)
    }

    fn store(handle: &mut [*mut c_void], state: SlaveState) -> Result<Status, SlaveError> {
        if handle[0].is_null() {
            handle[0] = FmuStateBox::into_raw(state);
        } else {
            // SAFETY: a non-null handle is a state of this FMU by the contract (magic-checked).
            unsafe { FmuStateBox::get(handle[0]) }?.state = state;
        }
        Ok(Status::Ok)
    }
}

/// Converts a C string, `None` for null or non-UTF-8.
///
/// # Safety
/// A non-null `ptr` must be NUL-terminated.
pub(crate) unsafe fn c_str<'a>(ptr: *const c_char) -> Option<&'a str> {
    if ptr.is_null() {
        return None;
    }
    // SAFETY: NUL-terminated by the contract.
    unsafe { std::ffi::CStr::from_ptr(ptr) }.to_str().ok()
}

/// Builds the unit of a resources folder (a driveline, an engine or a vehicle) and checks the
/// token; the error names the cause.
pub(crate) fn instantiate_slave(
    resources: &Path,
    token: Option<&str>,
) -> Result<Box<dyn Unit>, String> {
    let (slave, text): (Box<dyn Unit>, String) = match load_resources(resources)? {
        Resources::Driveline {
            model,
            engine,
            text,
        } => (
            Box::new(Slave::with_engine(model, engine.map(|e| *e))),
            text,
        ),
        Resources::Engine { table, file, text } => (
            Box::new(EngineUnit::new(table, &file).map_err(|e| e.to_string())?),
            text,
        ),
        Resources::Vehicle { table, file, text } => (
            Box::new(VehicleUnit::new(table, &file).map_err(|e| e.to_string())?),
            text,
        ),
    };
    let expected = instantiation_token(&text, slave.table());
    match token {
        Some(t) if t == expected => Ok(slave),
        Some(t) => Err(format!(
            "instantiation token/GUID {t} does not match the resources ({expected})"
        )),
        None => Err("the instantiation token/GUID is null".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_decode() {
        assert_eq!(
            path_from_file_uri("file:///tmp/a%20b/resources/"),
            Some(PathBuf::from("/tmp/a b/resources/"))
        );
        assert_eq!(
            path_from_file_uri("file:/tmp/x"),
            Some(PathBuf::from("/tmp/x"))
        );
        assert_eq!(
            path_from_file_uri("file://localhost/tmp/x"),
            Some(PathBuf::from("/tmp/x"))
        );
        assert_eq!(path_from_file_uri("http://x/y"), None);
        assert_eq!(path_from_file_uri("file:///tmp/%zz"), None);
    }

    #[test]
    fn every_state_but_fatal_allows_reset() {
        assert!(!Call::Reset.allowed().contains(Phase::Fatal));
        assert!(
            Phase::ALL[..6]
                .iter()
                .all(|&p| Call::Reset.allowed().contains(p))
        );
        assert_eq!(Call::DoStep.allowed(), Phases::of(&[Phase::StepComplete]));
        for p in Phase::ALL {
            assert_eq!(Phase::from_number(p.bit()), Some(p));
        }
        assert_eq!(Phase::from_number(0), None);
    }
}
