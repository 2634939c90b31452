//! The one interface the FMI layers drive: a co-simulation [`Unit`] (the driveline,
//! [`super::slave::Slave`]; the engine, [`super::engine_unit::EngineUnit`]), its errors and
//! their FMI status, the FMU state format, and the rules every unit applies in the same way
//! (variable look-up, what may be set when, the communication point and the step). No
//! `unsafe`, no FMI types: a new FMU is a new implementation of [`Unit`], with no C-ABI code.
#![forbid(unsafe_code)]

use super::variables::{Causality, VarType, Variable, VariableTable};
use crate::snapshot::{Kind, Reader, SnapshotError, Writer};
use crate::transient::TransientError;

/// FMI status of a failed call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// Success.
    Ok = 0,
    /// Success with a remark.
    Warning = 1,
    /// The step could not be completed; the instance is usable.
    Discard = 2,
    /// The call failed; the instance must be reset or restored.
    Error = 3,
    /// The instance is unusable.
    Fatal = 4,
}

/// Everything that can go wrong inside a unit.
#[derive(Debug, thiserror::Error)]
pub enum SlaveError {
    /// A value reference the FMU does not have.
    #[error("unknown value reference {0}")]
    UnknownValueReference(u32),
    /// A variable accessed with the wrong type.
    #[error("variable '{name}' (value reference {vr}) is not of type {expected}")]
    WrongType {
        /// Variable name.
        name: String,
        /// Value reference.
        vr: u32,
        /// The type of the accessor.
        expected: &'static str,
    },
    /// A variable that cannot be set now.
    #[error("variable '{name}' (value reference {vr}) cannot be set {when}")]
    NotSettable {
        /// Variable name.
        name: String,
        /// Value reference.
        vr: u32,
        /// Why: "(it is an output)", "after initialization (variability fixed)".
        when: &'static str,
    },
    /// NaN or infinite value.
    #[error("variable '{name}': value {value} is not a finite number")]
    NotFinite {
        /// Variable name.
        name: String,
        /// The value given.
        value: f64,
    },
    /// A value outside its range.
    #[error("'{name}' = {value}: {reason}")]
    BadParameter {
        /// Variable name.
        name: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        reason: &'static str,
    },
    /// The model with the start values is invalid.
    #[error("invalid parameter values (changed from the model file: {changed}): {source}")]
    InvalidModel {
        /// The parameters whose values differ from the model file.
        changed: String,
        /// Validation error naming element and field.
        source: Box<crate::model::ModelError>,
    },
    /// The engine model with the start values is invalid.
    #[error("invalid parameter values (changed from the engine file: {changed}): {source}")]
    InvalidEngine {
        /// The parameters whose values differ from the engine file.
        changed: String,
        /// Validation error naming section and field.
        source: Box<crate::engine::EngineError>,
    },
    /// The vehicle model with the start values is invalid.
    #[error("invalid parameter values (changed from the vehicle file: {changed}): {source}")]
    InvalidVehicle {
        /// The parameters whose values differ from the vehicle file.
        changed: String,
        /// Validation error naming the field.
        source: Box<crate::vehicle::VehicleError>,
    },
    /// The transient simulator refused the model or failed.
    #[error("transient engine: {0}")]
    Engine(Box<TransientError>),
    /// The communication point is not the unit's time.
    #[error("expected currentCommunicationPoint = {expected:.16} but was {actual:.16}")]
    TimeMismatch {
        /// The unit's time.
        expected: f64,
        /// The importer's communication point.
        actual: f64,
    },
    /// A communication step that is not positive.
    #[error("communicationStepSize = {step:e}: {reason}")]
    BadStep {
        /// Step requested.
        step: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// A step failed part way; the unit is rolled back to the step's start.
    #[error("the step failed at t = {at}: {source}; the FMU stays at t = {kept}")]
    StepFailed {
        /// Start of the internal step that failed.
        at: f64,
        /// The communication point the unit stays at.
        kept: f64,
        /// The simulator's error.
        source: Box<TransientError>,
    },
    /// A communication step that needs more internal steps than one call may take.
    #[error(
        "communicationStepSize = {step:e} needs {steps:e} internal steps of solver.step = {internal:e}; one call takes at most {limit} (split it into shorter communication steps)"
    )]
    TooManySteps {
        /// Step requested.
        step: f64,
        /// The internal step.
        internal: f64,
        /// Internal steps it would take.
        steps: f64,
        /// [`MAX_STEPS_PER_CALL`].
        limit: u64,
    },
    /// A step that would end past the experiment's stop time.
    #[error("the step would end at t = {end}, past stopTime = {stop}")]
    PastStopTime {
        /// End of the requested step.
        end: f64,
        /// The stop time given at setup.
        stop: f64,
    },
    /// A status the FMU cannot report (FMI 2 asks for Discard).
    #[error("{0}")]
    StatusUnavailable(String),
    /// A null pointer where an array or handle is required.
    #[error("argument '{0}' is a null pointer")]
    NullArgument(&'static str),
    /// A function of the standard this FMU does not implement.
    #[error("not supported by this FMU ({0})")]
    Unsupported(&'static str),
    /// Array lengths that disagree.
    #[error("{0}")]
    BadArgument(String),
    /// A serialized state that is not ours or is damaged.
    #[error("serialized FMU state rejected: {0}")]
    BadState(String),
}

impl From<SnapshotError> for SlaveError {
    fn from(e: SnapshotError) -> SlaveError {
        SlaveError::BadState(e.0)
    }
}

impl From<TransientError> for SlaveError {
    fn from(e: TransientError) -> SlaveError {
        SlaveError::Engine(Box::new(e))
    }
}

impl SlaveError {
    /// The one mapping from core errors to an FMI status (the same numbers in FMI 2 and 3).
    pub fn status(&self) -> Status {
        match self {
            SlaveError::StepFailed { .. } | SlaveError::StatusUnavailable(_) => Status::Discard,
            _ => Status::Error,
        }
    }
}

/// What the FMI 2 and FMI 3 layers call, whatever the FMU computes.
pub trait Unit {
    /// The variable table (value references).
    fn table(&self) -> &VariableTable;
    /// Back to the start values, not initialized (`fmi2Reset`, `fmi3Reset`).
    fn reset(&mut self);
    /// Sets the start time (`setupExperiment` / `enterInitializationMode`).
    fn set_start_time(&mut self, t: f64) -> Result<(), SlaveError>;
    /// Sets the stop time; `None` when the importer defined none.
    fn set_stop_time(&mut self, stop: Option<f64>) -> Result<(), SlaveError>;
    /// The communication time.
    fn time(&self) -> f64;
    /// Leaves initialization mode: applies the parameters; the remarks, each with its status
    /// (Warning for a warning, Ok for information).
    fn exit_initialization(&mut self) -> Result<Vec<(Status, String)>, SlaveError>;
    /// Reads variables of type `ty` into `out` (one per value reference).
    fn get(&mut self, vrs: &[u32], out: &mut [f64], ty: VarType) -> Result<(), SlaveError>;
    /// Sets variables of type `ty` (inputs any time, parameters before initialization only);
    /// nothing is changed when any value is refused.
    fn set(&mut self, vrs: &[u32], values: &[f64], ty: VarType) -> Result<(), SlaveError>;
    /// Sets time derivatives of inputs for the next step (FMI 2
    /// `fmi2SetRealInputDerivatives`).
    fn set_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), SlaveError>;
    /// Time derivatives of outputs at the current time (`fmi2GetRealOutputDerivatives`,
    /// `fmi3GetOutputDerivatives`).
    fn get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), SlaveError>;
    /// Advances from the communication point `t` by `h`.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError>;
    /// Warnings raised since initialization and not taken yet (the FMI layer logs each when
    /// the step that raised it returns).
    fn take_warnings(&mut self) -> Vec<String> {
        Vec::new()
    }
    /// Captures the state.
    fn snapshot(&self) -> SlaveState;
    /// Restores a captured state.
    fn restore(&mut self, s: &SlaveState) -> Result<(), SlaveError>;
    /// True once initialization mode has been left.
    fn is_initialized(&self) -> bool;

    /// The error for accessing value references through a type this FMU has no variables of
    /// (Ok when `vrs` is empty).
    fn no_variables_of_type(&self, vrs: &[u32], type_name: &'static str) -> Result<(), SlaveError> {
        match vrs.first() {
            None => Ok(()),
            Some(&vr) => Err(match self.table().get(vr) {
                Some(v) => SlaveError::WrongType {
                    name: v.name.clone(),
                    vr,
                    expected: type_name,
                },
                None => SlaveError::UnknownValueReference(vr),
            }),
        }
    }
}

/// The variable with value reference `vr`, if it is of type `ty`.
pub fn variable(table: &VariableTable, vr: u32, ty: VarType) -> Result<&Variable, SlaveError> {
    // Not `ok_or`: that builds the error (and drops it) on every successful look-up.
    let Some(v) = table.get(vr) else {
        return Err(SlaveError::UnknownValueReference(vr));
    };
    if v.var_type != ty {
        return Err(SlaveError::WrongType {
            name: v.name.clone(),
            vr,
            expected: match ty {
                VarType::Real => "Real/Float64",
                VarType::Integer => "Integer/Int32",
            },
        });
    }
    Ok(v)
}

/// The value references, orders and values of an input or output derivative call are as many
/// each, else the error giving the three counts.
pub fn check_derivative_arguments(
    vrs: usize,
    orders: usize,
    values: usize,
) -> Result<(), SlaveError> {
    if vrs == orders && vrs == values {
        Ok(())
    } else {
        Err(SlaveError::BadArgument(format!(
            "{vrs} value references, {orders} orders and {values} values"
        )))
    }
}

/// Whether `x` may be set into `v` now (inputs any time, parameters before initialization,
/// finite values only).
pub fn check_settable(v: &Variable, x: f64, initialized: bool) -> Result<(), SlaveError> {
    let vr = v.value_reference;
    match v.causality {
        Causality::Input => {}
        Causality::Parameter if !initialized => {}
        Causality::Parameter => {
            return Err(SlaveError::NotSettable {
                name: v.name.clone(),
                vr,
                when: "after initialization (variability fixed)",
            });
        }
        Causality::Output | Causality::CalculatedParameter | Causality::Independent => {
            return Err(SlaveError::NotSettable {
                name: v.name.clone(),
                vr,
                when: "(it is computed by the FMU)",
            });
        }
    }
    if !x.is_finite() {
        return Err(SlaveError::NotFinite {
            name: v.name.clone(),
            value: x,
        });
    }
    Ok(())
}

/// A finite start time.
pub fn checked_start_time(t: f64) -> Result<f64, SlaveError> {
    if t.is_finite() {
        Ok(t)
    } else {
        Err(SlaveError::NotFinite {
            name: "startTime".into(),
            value: t,
        })
    }
}

/// A stop time at or after the start time (or none).
pub fn checked_stop_time(stop: Option<f64>, start: f64) -> Result<Option<f64>, SlaveError> {
    if let Some(t) = stop
        && !(t.is_finite() && t >= start)
    {
        return Err(SlaveError::BadArgument(format!(
            "stopTime = {t} is not a finite time at or after startTime = {start}"
        )));
    }
    Ok(stop)
}

/// Most internal steps one `doStep` may take (10 s of simulated time at the default step;
/// 1.4 s of computing for the compact car under a constant torque, measured with the CLI): a
/// longer call would not return in a time an importer waits for.
pub const MAX_STEPS_PER_CALL: u64 = 100_000;

/// Checks a communication step from `t` by `h` of a unit at time `now` with internal step
/// `internal` (None: no internal steps) and stop time `stop`: `t` must be `now` within 1e-9
/// relative to `max(|now|, internal or h)`, `h` positive, the step not past the stop time.
/// Returns the full internal steps and the rest (0 when `h` is a multiple of the internal
/// step within 1e-9 relative).
pub fn split_step(
    now: f64,
    t: f64,
    h: f64,
    internal: Option<f64>,
    stop: Option<f64>,
) -> Result<(u64, f64), SlaveError> {
    let scale = internal.unwrap_or(h.abs());
    if !t.is_finite() || (t - now).abs() > 1e-9 * now.abs().max(scale) {
        return Err(SlaveError::TimeMismatch {
            expected: now,
            actual: t,
        });
    }
    if !h.is_finite() || h <= 0.0 {
        return Err(SlaveError::BadStep {
            step: h,
            reason: "must be positive and finite",
        });
    }
    if let Some(stop) = stop
        && t + h > stop + 1e-9 * stop.abs().max(scale)
    {
        return Err(SlaveError::PastStopTime { end: t + h, stop });
    }
    let Some(internal) = internal else {
        return Ok((1, 0.0));
    };
    let ratio = h / internal;
    let (full, rest) = if ratio.round() >= 1.0 && (ratio - ratio.round()).abs() <= 1e-9 * ratio {
        (ratio.round() as u64, 0.0)
    } else {
        let full = ratio.floor();
        (full as u64, h - full * internal)
    };
    if full.saturating_add(u64::from(rest > 0.0)) > MAX_STEPS_PER_CALL {
        return Err(SlaveError::TooManySteps {
            step: h,
            internal,
            steps: ratio.ceil(),
            limit: MAX_STEPS_PER_CALL,
        });
    }
    Ok((full, rest))
}

/// A captured FMU state: the values of the variables, the experiment's start time, the mode,
/// and the unit's own part (opaque here), enough to continue bit-exactly. Written in the one
/// state format ([`crate::snapshot`]), of the unit's kind: the values, the start time, the
/// mode, the initialization flag, then the unit's part.
#[derive(Debug, Clone, PartialEq)]
pub struct SlaveState {
    /// Which unit wrote it.
    pub(super) kind: Kind,
    pub(super) values: Vec<f64>,
    pub(super) start_time: f64,
    /// The importer-facing mode the state was captured in, as the FMI layer numbers its
    /// phases (opaque here).
    pub(super) mode: u32,
    /// Whether initialization mode had been left.
    pub(super) initialized: bool,
    /// The unit's part (a payload of [`Writer`] fields).
    pub(super) unit: Vec<u8>,
}

impl SlaveState {
    /// A state of a unit of `kind` (its mode recorded later by the FMI layer).
    pub fn of_unit(
        kind: Kind,
        values: Vec<f64>,
        start_time: f64,
        initialized: bool,
        unit: Vec<u8>,
    ) -> SlaveState {
        SlaveState {
            kind,
            values,
            start_time,
            mode: 0,
            initialized,
            unit,
        }
    }

    /// A reader of the unit's part, once the state is checked to be of a unit of `kind`
    /// with `count` variables.
    pub fn unit_part(&self, kind: Kind, count: usize) -> Result<Reader<'_>, SlaveError> {
        if self.kind != kind || self.values.len() != count {
            return Err(SlaveError::BadState(format!(
                "the state is of {} with {} variables, this FMU ({}) has {count}",
                self.kind.describe(),
                self.values.len(),
                kind.describe()
            )));
        }
        Ok(Reader::new(&self.unit))
    }

    /// Whether a parameter of `table` has another value (bits) in the state than in `values`.
    pub fn parameters_differ(&self, table: &VariableTable, values: &[f64]) -> bool {
        table
            .variables
            .iter()
            .zip(values)
            .zip(&self.values)
            .any(|((v, a), b)| v.causality == Causality::Parameter && a.to_bits() != b.to_bits())
    }

    /// The mode recorded with [`SlaveState::with_mode`] (0: none).
    pub fn mode(&self) -> u32 {
        self.mode
    }

    /// The state with the importer-facing mode it was captured in.
    pub fn with_mode(self, mode: u32) -> SlaveState {
        SlaveState { mode, ..self }
    }

    /// The state in the one state format.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new();
        w.f64s(&self.values);
        w.f64(self.start_time);
        w.u32(self.mode);
        w.flag(self.initialized);
        w.raw(&self.unit);
        w.seal(self.kind)
    }

    /// Reads [`SlaveState::to_bytes`] output of an FMU of either kind, rejecting anything
    /// damaged or foreign.
    pub fn from_bytes(b: &[u8]) -> Result<SlaveState, SlaveError> {
        let (kind, mut r) = Reader::open(b)?;
        if kind == Kind::Simulator {
            return Err(SlaveError::BadState(
                "the state is of a simulator, not of an FMU".into(),
            ));
        }
        let values = r.f64s()?;
        let start_time = r.f64()?;
        let mode = r.u32()?;
        let initialized = r.flag()?;
        let unit = r.rest().to_vec();
        Ok(SlaveState {
            kind,
            values,
            start_time,
            mode,
            initialized,
            unit,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_bytes_round_trip_and_reject_corruption() {
        let s = SlaveState {
            kind: Kind::EngineFmu,
            values: vec![1.0, 2.5],
            start_time: 0.5,
            mode: 2,
            initialized: true,
            unit: vec![7, 8, 9],
        };
        let b = s.to_bytes();
        assert_eq!(SlaveState::from_bytes(&b).unwrap(), s);
        for i in [0, 9, 12, b.len() / 2, b.len() - 1] {
            let mut c = b.clone();
            c[i] ^= 0x40;
            assert!(SlaveState::from_bytes(&c).is_err(), "flip at {i} accepted");
        }
        assert!(SlaveState::from_bytes(&b[..b.len() - 3]).is_err());
        // A simulator's state is not an FMU's.
        let e = SlaveState::from_bytes(&Writer::new().seal(Kind::Simulator))
            .unwrap_err()
            .to_string();
        assert!(e.contains("of a simulator"), "{e}");
        // The unit of one kind refuses a state of the other.
        let e = s.unit_part(Kind::DrivelineFmu, 2).unwrap_err().to_string();
        assert!(e.contains("of an engine FMU"), "{e}");
    }

    #[test]
    fn steps_split_into_internal_steps_and_a_rest() {
        assert_eq!(
            split_step(0.0, 0.0, 1e-3, Some(1e-4), None).unwrap(),
            (10, 0.0)
        );
        let (full, rest) = split_step(0.0, 0.0, 1.05e-3, Some(1e-4), None).unwrap();
        assert_eq!(full, 10);
        assert!((rest - 0.5e-4).abs() < 1e-15);
        assert_eq!(split_step(1.0, 1.0, 0.3, None, None).unwrap(), (1, 0.0));
        assert!(split_step(1.0, 1.1, 0.3, None, None).is_err());
        assert!(split_step(0.0, 0.0, -1.0, None, None).is_err());
        assert!(split_step(0.0, 0.0, 2.0, None, Some(1.0)).is_err());
        assert!(split_step(0.0, 0.0, 100.0, Some(1e-4), None).is_err());
    }
}
