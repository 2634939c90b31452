//! The engine model as a co-simulation [`Unit`] (`Engine.fmu`): the torque on the crank at
//! the crank speed, angle and throttle the importer sets, with its time derivative at those
//! inputs, the cycle-mean torque and the cylinder pressures; every float field of the engine
//! file a parameter. The engine is state-free in the crank's angle and speed, so a step only
//! advances the time (and keeps the speed it started from, for the torque's derivative), and
//! the outputs depend directly on the inputs (ModelStructure says so).
#![forbid(unsafe_code)]

use super::unit::{
    SlaveError, SlaveState, Status, Unit, check_derivative_arguments, check_settable,
    checked_start_time, checked_stop_time, split_step, variable,
};
use super::variables::{Binding, Causality, VarType, VariableTable, edited_file};
use crate::engine::{Engine, OperatingPoint};
use crate::io::EngineFile;
use crate::snapshot::{Kind, Writer};

/// Start value of the `speed` input, rad/s (1000 rpm, the driveline's `initial_rpm`).
const START_SPEED: f64 = 1000.0 * std::f64::consts::PI / 30.0;

/// One instance of the engine FMU.
pub struct EngineUnit {
    /// The engine file as read (its table) and its name for messages.
    file_table: toml::Table,
    file: String,
    table: VariableTable,
    values: Vec<f64>,
    /// The engine of the start values, and of the parameters once initialized.
    engine: Engine,
    start_time: f64,
    stop_time: Option<f64>,
    /// Time since the start.
    elapsed: f64,
    initialized: bool,
    /// Parameters changed since the engine was built.
    dirty: bool,
    /// The time and the speed input at the start of the last step: the speed's rate for the
    /// torque's derivative.
    last_speed: Option<(f64, f64)>,
    /// The last cycle mean computed: (speed, throttle) bits and the mean.
    mean: Option<([u64; 2], f64)>,
}

impl EngineUnit {
    /// An instance of the engine of `file_table` (an engine file's table, validated here;
    /// `file` names it in messages).
    pub fn new(file_table: toml::Table, file: &str) -> Result<EngineUnit, SlaveError> {
        let spec = EngineFile::from_table(file_table.clone(), file, None).map_err(|source| {
            SlaveError::InvalidEngine {
                changed: String::new(),
                source: Box::new(source),
            }
        })?;
        let table = VariableTable::engine(&file_table, spec.geometry.cylinders, START_SPEED);
        let values = table
            .variables
            .iter()
            .map(|v| v.start.unwrap_or(0.0))
            .collect();
        Ok(EngineUnit {
            file_table,
            file: file.to_string(),
            table,
            values,
            engine: Engine::new(spec),
            start_time: 0.0,
            stop_time: None,
            elapsed: 0.0,
            initialized: false,
            dirty: false,
            last_speed: None,
            mean: None,
        })
    }

    /// The value of the variable bound to `binding`.
    fn input(&self, binding: &Binding) -> f64 {
        let at = self
            .table
            .variables
            .iter()
            .position(|v| &v.binding == binding)
            .expect("every engine table has its inputs");
        self.values[at]
    }

    /// Rebuilds the engine from the parameters (the engine file with their values) when they
    /// changed since it was built.
    fn ensure_engine(&mut self) -> Result<(), SlaveError> {
        if !self.dirty {
            return Ok(());
        }
        let (table, changed) = edited_file(&self.file_table, &self.table, &self.values);
        let spec = EngineFile::from_table(table, &self.file, None).map_err(|source| {
            SlaveError::InvalidEngine {
                changed,
                source: Box::new(source),
            }
        })?;
        self.engine = Engine::new(spec);
        self.mean = None;
        self.dirty = false;
        Ok(())
    }

    fn point(&self) -> OperatingPoint {
        self.engine
            .operating_point(self.input(&Binding::Throttle), true)
    }
}

impl Unit for EngineUnit {
    fn table(&self) -> &VariableTable {
        &self.table
    }

    fn reset(&mut self) {
        let fresh = EngineUnit::new(self.file_table.clone(), &self.file)
            .expect("the engine file was valid at instantiation");
        *self = fresh;
    }

    fn set_start_time(&mut self, t: f64) -> Result<(), SlaveError> {
        self.start_time = checked_start_time(t)?;
        Ok(())
    }

    fn set_stop_time(&mut self, stop: Option<f64>) -> Result<(), SlaveError> {
        self.stop_time = checked_stop_time(stop, self.start_time)?;
        Ok(())
    }

    fn time(&self) -> f64 {
        self.start_time + self.elapsed
    }

    fn exit_initialization(&mut self) -> Result<Vec<(Status, String)>, SlaveError> {
        self.ensure_engine()?;
        self.initialized = true;
        Ok(Vec::new())
    }

    fn get(&mut self, vrs: &[u32], out: &mut [f64], ty: VarType) -> Result<(), SlaveError> {
        self.ensure_engine()?;
        let point = self.point();
        let (speed, angle) = (
            self.input(&Binding::CrankSpeed),
            self.input(&Binding::CrankAngle),
        );
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match variable(&self.table, vr, ty)?.binding {
                Binding::Time => self.time(),
                Binding::CrankTorque => self.engine.torque(&point, angle, speed).total,
                Binding::MeanTorque => {
                    let key = [speed.to_bits(), point.throttle.to_bits()];
                    match self.mean {
                        Some((k, mean)) if k == key => mean,
                        _ => {
                            let mean = self.engine.mean_torque(&point, speed, 1.0);
                            self.mean = Some((key, mean));
                            mean
                        }
                    }
                }
                Binding::CylinderPressure(c) => self.engine.cylinder_pressure(&point, c, angle).0,
                Binding::ReciprocatingInertia => self.engine.mean_reciprocating_inertia(),
                _ => self.values[vr as usize],
            };
        }
        Ok(())
    }

    fn set(&mut self, vrs: &[u32], values: &[f64], ty: VarType) -> Result<(), SlaveError> {
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = variable(&self.table, vr, ty)?;
            check_settable(v, x, self.initialized)?;
            if v.binding == Binding::Throttle && !(0.0..=1.0).contains(&x) {
                return Err(SlaveError::BadParameter {
                    name: v.name.clone(),
                    value: x,
                    reason: "must be in [0, 1] (0: idle, 1: full load)",
                });
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            if self.table.variables[vr as usize].causality == Causality::Parameter
                && self.values[vr as usize] != x
            {
                self.dirty = true;
            }
            self.values[vr as usize] = x;
        }
        Ok(())
    }

    fn set_input_derivatives(&mut self, _: &[u32], _: &[i32], _: &[f64]) -> Result<(), SlaveError> {
        Err(SlaveError::Unsupported(
            "the engine's outputs follow its inputs directly: canInterpolateInputs is false",
        ))
    }

    /// The outputs' first time derivatives at the inputs as they are, the crank turning at
    /// `speed`: for the torque `dT/dtheta speed + dT/dspeed speed'`, with the speed's rate
    /// `speed'` from the speed inputs of this and the last communication point (0 before the
    /// first step; without it the coupling stays first order in the communication step where
    /// the speed swings with the firing pulses), `dp/dtheta speed` for a pressure, 0 for the
    /// cycle mean.
    fn get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), SlaveError> {
        check_derivative_arguments(vrs.len(), orders.len(), out.len())?;
        self.ensure_engine()?;
        let point = self.point();
        let (speed, angle) = (
            self.input(&Binding::CrankSpeed),
            self.input(&Binding::CrankAngle),
        );
        let now = self.time();
        let acceleration = match self.last_speed {
            Some((t, w)) if now > t => (speed - w) / (now - t),
            _ => 0.0,
        };
        for ((&vr, &order), o) in vrs.iter().zip(orders).zip(out.iter_mut()) {
            let v = variable(&self.table, vr, VarType::Real)?;
            if order != 1 {
                return Err(SlaveError::BadArgument(format!(
                    "variable '{}': derivative order {order}: maxOutputDerivativeOrder is 1",
                    v.name
                )));
            }
            *o = match v.binding {
                Binding::CrankTorque => {
                    let torque = self.engine.torque(&point, angle, speed);
                    torque.by_angle * speed + torque.by_speed * acceleration
                }
                Binding::MeanTorque => 0.0,
                Binding::CylinderPressure(c) => {
                    self.engine.cylinder_pressure(&point, c, angle).1 * speed
                }
                _ => {
                    return Err(SlaveError::BadArgument(format!(
                        "variable '{}' is not an output: it has no output derivative",
                        v.name
                    )));
                }
            };
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        split_step(self.time(), t, h, None, self.stop_time)?;
        self.last_speed = Some((self.time(), self.input(&Binding::CrankSpeed)));
        self.elapsed += h;
        Ok(())
    }

    /// Captures the state; the engine's part is the time since the start and the time and
    /// speed the last step started from (NaN for none).
    fn snapshot(&self) -> SlaveState {
        let mut w = Writer::new();
        w.f64(self.elapsed);
        let (t, speed) = self.last_speed.unwrap_or((f64::NAN, f64::NAN));
        w.f64(t);
        w.f64(speed);
        SlaveState::of_unit(
            Kind::EngineFmu,
            self.values.clone(),
            self.start_time,
            self.initialized,
            w.into_payload(),
        )
    }

    fn restore(&mut self, s: &SlaveState) -> Result<(), SlaveError> {
        let mut r = s.unit_part(Kind::EngineFmu, self.values.len())?;
        let elapsed = r.f64()?;
        let last = (r.f64()?, r.f64()?);
        r.finish()?;
        if !elapsed.is_finite() || last.0.is_nan() != last.1.is_nan() {
            return Err(SlaveError::BadState("bad engine part".into()));
        }
        let params_differ = s.parameters_differ(&self.table, &self.values);
        self.values.clone_from(&s.values);
        if params_differ {
            self.dirty = true;
            self.ensure_engine()?;
        }
        self.start_time = s.start_time;
        self.elapsed = elapsed;
        self.last_speed = Some(last).filter(|l| !l.0.is_nan());
        self.initialized = s.initialized;
        Ok(())
    }

    fn is_initialized(&self) -> bool {
        self.initialized
    }
}
