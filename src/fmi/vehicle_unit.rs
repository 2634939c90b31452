//! The slip-tyre vehicle as a co-simulation [`Unit`] (`Vehicle.fmu`): the driven wheels'
//! speeds and the grade in, the tyres' torques on the wheels (`-Fx R`, for a driveline's
//! ports), forces, loads and slips, and the body's motion out; every float field of the
//! vehicle file and `initial_velocity` parameters.
//!
//! A communication step integrates the vehicle over it with its own fourth-order Runge-Kutta
//! steps of at most [`crate::vehicle::MAX_INTERNAL_STEP`] ([`Vehicle::advance`]), the driven
//! wheels' speeds held at their inputs, or, with FMI 2 input derivatives of order 1, going
//! linearly from them along the slope given. The outputs are taken at the inputs as they are
//! (the tyre forces depend directly on the driven wheels' speeds through the low-speed damping
//! and on the grade through the loads, as ModelStructure says).
#![forbid(unsafe_code)]

use super::unit::{
    SlaveError, SlaveState, Status, Unit, check_derivative_arguments, check_settable,
    checked_start_time, checked_stop_time, split_step, variable,
};
use super::variables::{Binding, Causality, Param, VarType, VariableTable, edited_file};
use crate::io::VehicleFile;
use crate::snapshot::{Kind, Writer};
use crate::vehicle::{Forces, Vehicle, VehicleState, WHEELS};

/// Start value of `initial_velocity`, m/s: the compact car in 2nd gear at the driveline FMU's
/// 1000 rpm (1000 rpm / 7.93 x 0.287 m).
pub const START_VELOCITY: f64 = 3.79;

/// One instance of the vehicle FMU.
pub struct VehicleUnit {
    /// The vehicle file as read (its table) and its name for messages.
    file_table: toml::Table,
    file: String,
    table: VariableTable,
    values: Vec<f64>,
    /// The vehicle of the start values; of the parameters once initialized.
    vehicle: Vehicle,
    /// Value references of the driven wheels' speed inputs (per wheel, None when undriven)
    /// and of the grade.
    speed_vrs: [Option<usize>; WHEELS],
    grade_vr: usize,
    /// The driven wheels' speed slopes for the next communication step (FMI 2 input
    /// derivatives of order 1), rad/s².
    slopes: [f64; WHEELS],
    start_time: f64,
    stop_time: Option<f64>,
    initialized: bool,
    /// Parameters changed since the vehicle was built.
    dirty: bool,
}

impl VehicleUnit {
    /// An instance of the vehicle of `file_table` (a vehicle file's table, validated here;
    /// `file` names it in messages).
    pub fn new(file_table: toml::Table, file: &str) -> Result<VehicleUnit, SlaveError> {
        let spec = VehicleFile::from_table(file_table.clone(), file)
            .map_err(|source| SlaveError::InvalidVehicle {
                changed: String::new(),
                source: Box::new(source),
            })?
            .spec;
        let driven = std::array::from_fn(|w| spec.axle(w).driven);
        let table = VariableTable::vehicle(&file_table, driven, START_VELOCITY);
        let values = table
            .variables
            .iter()
            .map(|v| v.start.unwrap_or(0.0))
            .collect();
        let position = |binding: Binding| {
            table
                .variables
                .iter()
                .position(|v| v.binding == binding && v.causality == Causality::Input)
        };
        let speed_vrs = std::array::from_fn(|w| position(Binding::WheelSpeed(w)));
        let grade_vr = position(Binding::Grade).expect("every vehicle table has the grade");
        Ok(VehicleUnit {
            file_table,
            file: file.to_string(),
            values,
            vehicle: Vehicle::new(spec, START_VELOCITY),
            table,
            speed_vrs,
            grade_vr,
            slopes: [0.0; WHEELS],
            start_time: 0.0,
            stop_time: None,
            initialized: false,
            dirty: true,
        })
    }

    fn param(&self, p: &Param) -> f64 {
        let at = self
            .table
            .variables
            .iter()
            .position(|v| v.binding == Binding::Param(p.clone()))
            .expect("every vehicle table has its parameters");
        self.values[at]
    }

    /// The driven wheels' speeds as set (0 for undriven wheels).
    fn driven_speeds(&self) -> [f64; WHEELS] {
        self.speed_vrs
            .map(|vr| vr.map_or(0.0, |vr| self.values[vr]))
    }

    /// Rebuilds the vehicle from the parameters (the file with their values) at
    /// `initial_velocity` when they changed since it was built.
    fn ensure_vehicle(&mut self) -> Result<(), SlaveError> {
        if !self.dirty {
            return Ok(());
        }
        let (table, changed) = edited_file(&self.file_table, &self.table, &self.values);
        let spec = VehicleFile::from_table(table, &self.file)
            .map_err(|source| SlaveError::InvalidVehicle {
                changed,
                source: Box::new(source),
            })?
            .spec;
        self.vehicle = Vehicle::new(spec, self.param(&Param::InitialVelocity));
        self.dirty = false;
        Ok(())
    }

    /// The forces at the current state with the driven wheels at their inputs.
    fn forces(&self) -> (VehicleState, Forces) {
        let state = self.vehicle.state_at(self.driven_speeds());
        let forces = self.vehicle.forces(&state, self.values[self.grade_vr]);
        (state, forces)
    }
}

impl Unit for VehicleUnit {
    fn table(&self) -> &VariableTable {
        &self.table
    }

    fn reset(&mut self) {
        let fresh = VehicleUnit::new(self.file_table.clone(), &self.file)
            .expect("the vehicle file was valid at instantiation");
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
        self.start_time + self.vehicle.time()
    }

    fn exit_initialization(&mut self) -> Result<Vec<(Status, String)>, SlaveError> {
        self.ensure_vehicle()?;
        self.initialized = true;
        Ok(Vec::new())
    }

    fn get(&mut self, vrs: &[u32], out: &mut [f64], ty: VarType) -> Result<(), SlaveError> {
        self.ensure_vehicle()?;
        let (state, forces) = self.forces();
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            let v = variable(&self.table, vr, ty)?;
            *o = match v.binding {
                Binding::Time => self.time(),
                Binding::WheelSpeed(w) if v.causality == Causality::Output => state.wheel_speed[w],
                Binding::WheelTorque(w) => -forces.fx[w] * self.vehicle.spec().axle(w).tyre.radius,
                Binding::TyreForce(w) => forces.fx[w],
                Binding::TyreLoad(w) => forces.fz[w],
                Binding::Slip(w) => state.slip[w],
                Binding::VehicleVelocity => state.velocity,
                Binding::VehiclePosition => state.position,
                Binding::VehicleAcceleration => forces.acceleration,
                _ => self.values[vr as usize],
            };
        }
        Ok(())
    }

    fn set(&mut self, vrs: &[u32], values: &[f64], ty: VarType) -> Result<(), SlaveError> {
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = variable(&self.table, vr, ty)?;
            check_settable(v, x, self.initialized)?;
            if v.binding == Binding::Grade && x.abs() >= 0.5 * std::f64::consts::PI {
                return Err(SlaveError::BadParameter {
                    name: v.name.clone(),
                    value: x,
                    reason: "a grade lies within (-pi/2, pi/2) rad",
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

    /// Slopes of the driven wheels' speeds over the next communication step (order 1; the
    /// step after them clears them).
    fn set_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), SlaveError> {
        check_derivative_arguments(vrs.len(), orders.len(), values.len())?;
        let mut updates = Vec::with_capacity(vrs.len());
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = variable(&self.table, vr, VarType::Real)?;
            let wheel = match v.binding {
                Binding::WheelSpeed(w) if v.causality == Causality::Input => w,
                _ => {
                    return Err(SlaveError::NotSettable {
                        name: v.name.clone(),
                        vr,
                        when: "as a derivative (only the wheel speeds have derivatives)",
                    });
                }
            };
            if order != 1 {
                return Err(SlaveError::BadArgument(format!(
                    "variable '{}': derivative order {order}: the vehicle takes the wheel \
                     speeds' slopes (order 1)",
                    v.name
                )));
            }
            if !x.is_finite() {
                return Err(SlaveError::NotFinite {
                    name: format!("derivative of '{}'", v.name),
                    value: x,
                });
            }
            updates.push((wheel, x));
        }
        for (wheel, x) in updates {
            self.slopes[wheel] = x;
        }
        Ok(())
    }

    fn get_output_derivatives(
        &mut self,
        _: &[u32],
        _: &[i32],
        _: &mut [f64],
    ) -> Result<(), SlaveError> {
        Err(SlaveError::Unsupported("maxOutputDerivativeOrder is 0"))
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        split_step(self.time(), t, h, None, self.stop_time)?;
        let from = self.driven_speeds();
        let to = std::array::from_fn(|w| from[w] + self.slopes[w] * h);
        let grade = self.values[self.grade_vr];
        let saved = (*self.vehicle.state(), self.vehicle.time());
        self.vehicle.advance(h, from, to, grade);
        let state = self.vehicle.state();
        let finite = [state.velocity, state.position]
            .iter()
            .chain(&state.slip)
            .chain(&state.wheel_speed)
            .all(|x| x.is_finite());
        if !finite {
            self.vehicle.set_state(saved.0, saved.1);
            return Err(SlaveError::BadArgument(format!(
                "the step from t = {t} s over {h} s left the vehicle's state not finite (wheel \
                 speeds {from:?} rad/s, grade {grade} rad): an input far out of range"
            )));
        }
        self.slopes = [0.0; WHEELS];
        Ok(())
    }

    /// Captures the state; the vehicle's part: its time, its state (velocity, position, the
    /// slips and the wheel speeds) and the wheel speeds' slopes.
    fn snapshot(&self) -> SlaveState {
        let mut w = Writer::new();
        let s = self.vehicle.state();
        w.f64(self.vehicle.time());
        w.f64(s.velocity);
        w.f64(s.position);
        w.f64s(&s.slip);
        w.f64s(&s.wheel_speed);
        w.f64s(&self.slopes);
        SlaveState::of_unit(
            Kind::VehicleFmu,
            self.values.clone(),
            self.start_time,
            self.initialized,
            w.into_payload(),
        )
    }

    fn restore(&mut self, s: &SlaveState) -> Result<(), SlaveError> {
        let mut r = s.unit_part(Kind::VehicleFmu, self.values.len())?;
        let time = r.f64()?;
        let (velocity, position) = (r.f64()?, r.f64()?);
        let wheels = |x: Vec<f64>| -> Result<[f64; WHEELS], SlaveError> {
            x.try_into()
                .map_err(|_| SlaveError::BadState("a vehicle has four wheels".into()))
        };
        let slip = wheels(r.f64s()?)?;
        let wheel_speed = wheels(r.f64s()?)?;
        let slopes = wheels(r.f64s()?)?;
        r.finish()?;
        let params_differ = s.parameters_differ(&self.table, &self.values);
        self.values.clone_from(&s.values);
        if params_differ {
            self.dirty = true;
        }
        self.ensure_vehicle()?;
        self.vehicle.set_state(
            VehicleState {
                velocity,
                position,
                slip,
                wheel_speed,
            },
            time,
        );
        self.slopes = slopes;
        self.start_time = s.start_time;
        self.initialized = s.initialized;
        Ok(())
    }

    fn is_initialized(&self) -> bool {
        self.initialized
    }
}
