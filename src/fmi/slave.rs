//! The driveline as a co-simulation [`Unit`]: parameters, initialization, stepping, values by
//! value reference and its part of the FMU state.
//!
//! Communication steps ([`split_step`]): `do_step(t, h)` requires `t` to equal the slave's
//! time (within 1e-9 relative to `max(|t|, step)`) and `h` to be positive; it then takes the
//! internal steps of `solver.step` that fit in `h` with the input torque held, and a shortened
//! last one for the rest when `h` is not a multiple of the internal step within 1e-9 relative
//! (a Newmark step of that length, with its own operator: the rest of a step after a switch
//! is taken the same way). A step past the stop time the importer defined is refused. A step
//! that fails part way (the simulator's iteration, or a state no longer finite) is rolled
//! back: the slave stays at `t`.
#![forbid(unsafe_code)]

use super::unit::{
    SlaveError, SlaveState, Status, Unit, check_derivative_arguments, check_settable,
    checked_start_time, checked_stop_time, split_step, variable,
};
use super::variables::{Binding, Causality, Param, VarType, VariableTable, apply_parameters};
use crate::assembly::{ElementId, NodeId};
use crate::engine::{Engine, OperatingPoint};
use crate::model::Model;
use crate::snapshot::{Kind, Writer};
use crate::transient::scenario::{MAX_STEP, MIN_STEP};
use crate::transient::{
    PortLaw, Simulator, SimulatorState, SolverOptions, TorqueInput, TorqueLaw, TransientError,
};

/// Default engine speed at the start, rpm (the `initial_rpm` start value).
pub const DEFAULT_INITIAL_RPM: f64 = 1000.0;

/// The engine torque of a step: the law's, or held at `torque` when there is none.
fn torque_input<'a>(law: &'a Option<InputLaw<'_>>, torque: f64) -> TorqueInput<'a> {
    match law {
        Some(law) => TorqueInput::Law(law),
        None => TorqueInput::Held(torque),
    }
}

/// One co-simulation instance over the transient simulator.
pub struct Slave {
    model: Model,
    /// The engine model inside the FMU: its torque at the crank's angle and speed, at the
    /// `throttle` input, drives the input node beside `engine_torque`.
    engine: Option<Engine>,
    table: VariableTable,
    /// Current value of every variable (parameters as set, input as set; outputs unused).
    values: Vec<f64>,
    start_time: f64,
    simulator: Option<Simulator>,
    /// Parameters changed since the simulator was built.
    dirty: bool,
    initialized: bool,
    /// Value reference of the internal step (read at every doStep).
    step_vr: usize,
    /// Value reference of the `throttle` input (with an engine model).
    throttle_vr: Option<usize>,
    /// The inputs (`engine_torque`, `throttle`) the simulator's current torque was computed
    /// at, under an engine model: a step whose inputs are these continues the torque the last
    /// step ended with, as the CLI's transient does (None: set the torque at the next step).
    /// With input derivatives, the expansions' values at the step's end.
    law_inputs: Option<[f64; 2]>,
    /// The derivatives of order 1 and 2 of `engine_torque`, `throttle` and each port's load
    /// for the next communication step ([`Slave::set_input_derivatives`]).
    input_derivatives: Vec<[f64; 2]>,
    /// Value references of the ports' load inputs, in the model's port order.
    port_vrs: Vec<usize>,
    /// Work space of [`Unit::do_step`]: the ports' loads over the step and at its start.
    port_expansions: Vec<InputExpansion>,
    port_loads: Vec<f64>,
    /// Work space of [`Slave::get`]: the coordinates of the speeds read and their values.
    speed_dofs: Vec<NodeId>,
    speeds: Vec<f64>,
    /// The simulator state at the start of the current communication step, restored when the
    /// step fails (so that a failed step leaves the slave where it was).
    rollback: SimulatorState,
    /// The experiment's stop time, when the importer defined one: no step goes past it.
    stop_time: Option<f64>,
    /// The simulator's warnings already given to the importer ([`Unit::take_warnings`]).
    reported: Vec<String>,
}

/// The value reference of a solver parameter (every table has them).
fn parameter_vr(table: &VariableTable, p: &Param) -> usize {
    table
        .variables
        .iter()
        .position(|v| v.binding == Binding::Param(p.clone()))
        .expect("solver parameters are in every table")
}

/// Highest order of the input derivatives the FMU uses (FMI 2 `fmi2SetRealInputDerivatives`).
pub const MAX_INPUT_DERIVATIVE_ORDER: i32 = 2;

/// An input over a communication step: its value at the step's start and its first and second
/// time derivatives there (zero unless the importer set them).
type InputExpansion = [f64; 3];

/// The value of an input `s` seconds into the communication step: `u + u' s + u'' s²/2`
/// (exactly `u` without derivatives).
fn expand(u: &InputExpansion, s: f64) -> f64 {
    u[0] + s * (u[1] + 0.5 * s * u[2])
}

/// The torque on the input node over a communication step, when it is not simply held: the
/// external torque's expansion, plus the engine model's torque at the crank angle and speed and
/// at the throttle of the time (its operating point cached when the throttle is held).
struct InputLaw<'a> {
    /// The simulator's time at the communication point.
    from: f64,
    torque: InputExpansion,
    throttle: InputExpansion,
    engine: Option<(&'a Engine, Option<OperatingPoint>)>,
}

impl InputLaw<'_> {
    /// The engine's operating point `s` seconds into the step.
    fn point(&self, engine: &Engine, held: Option<OperatingPoint>, s: f64) -> OperatingPoint {
        held.unwrap_or_else(|| {
            engine.operating_point(expand(&self.throttle, s).clamp(0.0, 1.0), true)
        })
    }
}

/// The ports' loads over a communication step from the simulator's time `from`.
struct PortInputs<'a> {
    from: f64,
    expansions: &'a [InputExpansion],
}

impl PortLaw for PortInputs<'_> {
    fn loads(&self, t: f64, out: &mut [f64]) {
        for (o, u) in out.iter_mut().zip(self.expansions) {
            *o = expand(u, t - self.from);
        }
    }
}

impl TorqueLaw for InputLaw<'_> {
    fn torque(&self, t: f64, angle: f64, speed: f64) -> f64 {
        let s = t - self.from;
        let external = expand(&self.torque, s);
        match self.engine {
            None => external,
            Some((engine, held)) => {
                external
                    + engine
                        .torque(&self.point(engine, held, s), angle, speed)
                        .total
            }
        }
    }

    fn magnitude(&self, t: f64) -> f64 {
        let s = t - self.from;
        let external = expand(&self.torque, s).abs();
        match self.engine {
            None => external,
            Some((engine, held)) => external + engine.torque_scale(&self.point(engine, held, s)),
        }
    }

    fn depends_on_state(&self) -> bool {
        self.engine.is_some()
    }
}

impl Slave {
    /// A new instance of `model` with the default solver options and start values.
    pub fn new(model: Model) -> Slave {
        Slave::with_engine(model, None)
    }

    /// A new instance of `model` driven by `engine` (when given) at the `throttle` input.
    pub fn with_engine(model: Model, engine: Option<Engine>) -> Slave {
        let table = VariableTable::new(
            &model,
            &SolverOptions::default(),
            DEFAULT_INITIAL_RPM,
            engine.is_some(),
        );
        let values = table
            .variables
            .iter()
            .map(|v| v.start.unwrap_or(0.0))
            .collect();
        let step_vr = parameter_vr(&table, &Param::Step);
        let throttle_vr = table
            .variables
            .iter()
            .position(|v| v.binding == Binding::Throttle);
        let port_vrs: Vec<usize> = (0..model.ports.len())
            .map(|j| {
                table
                    .variables
                    .iter()
                    .position(|v| v.binding == Binding::PortLoad(j))
                    .expect("every port has its load input")
            })
            .collect();
        let ports = port_vrs.len();
        Slave {
            model,
            engine,
            table,
            values,
            start_time: 0.0,
            simulator: None,
            dirty: true,
            initialized: false,
            step_vr,
            throttle_vr,
            law_inputs: None,
            input_derivatives: vec![[0.0; 2]; 2 + ports],
            port_vrs,
            port_expansions: vec![[0.0; 3]; ports],
            port_loads: vec![0.0; ports],
            speed_dofs: Vec::new(),
            speeds: Vec::new(),
            rollback: SimulatorState::default(),
            stop_time: None,
            reported: Vec::new(),
        }
    }

    fn param_value(&self, p: &Param) -> f64 {
        self.values[parameter_vr(&self.table, p)]
    }

    fn step(&self) -> f64 {
        self.values[self.step_vr]
    }

    /// The inputs' expansions over the next communication step: `engine_torque`, `throttle`
    /// (zero without an engine model).
    fn expansions(&self) -> [InputExpansion; 2] {
        let (d_torque, d_throttle) = (self.input_derivatives[0], self.input_derivatives[1]);
        [
            [self.values[1], d_torque[0], d_torque[1]],
            [
                self.throttle_vr.map_or(0.0, |vr| self.values[vr]),
                d_throttle[0],
                d_throttle[1],
            ],
        ]
    }

    /// The torque law of the next communication step from the simulator's time `from`: None
    /// when the torque is simply held (no engine model, no input derivatives). Of the fields,
    /// not of `self`, so that the simulator can step under it.
    fn input_law(
        engine: Option<&Engine>,
        [torque, throttle]: [InputExpansion; 2],
        from: f64,
    ) -> Option<InputLaw<'_>> {
        let varying = |u: &InputExpansion| u[1] != 0.0 || u[2] != 0.0;
        if engine.is_none() && !varying(&torque) {
            return None;
        }
        Some(InputLaw {
            from,
            torque,
            throttle,
            engine: engine.map(|e| {
                let held = (!varying(&throttle)).then(|| e.operating_point(throttle[0], true));
                (e, held)
            }),
        })
    }

    /// The solver options of the parameters: `solver.modes` and `solver.max_frequency` at 0
    /// are not set, and neither set is the default of [`SolverOptions::retaining`] (the modes
    /// up to `1 / (10 solver.step)`).
    fn options(&self) -> SolverOptions {
        let modes = self.param_value(&Param::Modes);
        let max_frequency = self.param_value(&Param::MaxFrequency);
        SolverOptions {
            step: self.step(),
            modal_damping: self.param_value(&Param::ModalDamping),
            ..SolverOptions::default()
        }
        .retaining(
            (modes >= 1.0).then_some(modes as usize),
            (max_frequency > 0.0).then_some(max_frequency),
        )
    }

    /// Builds (or rebuilds after parameter changes) and initializes the simulator.
    fn ensure_simulator(&mut self) -> Result<&mut Simulator, SlaveError> {
        if self.dirty || self.simulator.is_none() {
            let physical: Vec<(&Param, f64)> = self
                .table
                .variables
                .iter()
                .zip(&self.values)
                .filter_map(|(v, &x)| match &v.binding {
                    Binding::Param(p) => Some((p, x)),
                    _ => None,
                })
                .collect();
            let model = apply_parameters(&self.model, &physical).map_err(|source| {
                let changed = self
                    .table
                    .variables
                    .iter()
                    .zip(&self.values)
                    .filter(|(v, x)| v.causality == Causality::Parameter && v.start != Some(**x))
                    .map(|(v, x)| format!("{} = {x}", v.name))
                    .collect::<Vec<_>>()
                    .join(", ");
                SlaveError::InvalidModel {
                    changed,
                    source: Box::new(source),
                }
            })?;
            let mut model = model;
            if let Some(engine) = &self.engine {
                engine.add_reciprocating_inertia(&mut model);
            }
            let mut sim = Simulator::new(&model, self.options())?;
            for (l, &vr) in self.port_loads.iter_mut().zip(&self.port_vrs) {
                *l = self.values[vr];
            }
            sim.set_port_loads(&self.port_loads)?;
            let rpm = self.param_value(&Param::InitialRpm);
            // Under an engine model: the quasi-static state under its cycle-mean torque, then
            // its torque at the initial crank angle and speed.
            let inputs = self.expansions();
            let mean = self.engine.as_ref().map_or(0.0, |engine| {
                let point = engine.operating_point(inputs[1][0], true);
                engine.mean_torque(&point, rpm * std::f64::consts::PI / 30.0, 1.0)
            });
            sim.initialize_at(
                rpm,
                self.values[1] + mean,
                self.param_value(&Param::InitialAngle),
            )?;
            if let Some(law) = Self::input_law(self.engine.as_ref(), inputs, 0.0) {
                let input = sim.assembly().input_node();
                sim.set_torque(law.torque(0.0, sim.angle(input), sim.speed(input)))?;
            }
            self.law_inputs = Some([inputs[0][0], inputs[1][0]]);
            self.simulator = Some(sim);
            self.dirty = false;
        }
        Ok(self.simulator.as_mut().expect("just built"))
    }
}

impl Unit for Slave {
    /// The variable table (value references).
    fn table(&self) -> &VariableTable {
        &self.table
    }

    /// Back to the start values, not initialized (`fmi2Reset`).
    fn reset(&mut self) {
        *self = Slave::with_engine(self.model.clone(), self.engine.take());
    }

    /// Sets the start time (`setupExperiment` / `enterInitializationMode`).
    fn set_start_time(&mut self, t: f64) -> Result<(), SlaveError> {
        self.start_time = checked_start_time(t)?;
        Ok(())
    }

    /// Sets the stop time (`setupExperiment` / `enterInitializationMode` with
    /// `stopTimeDefined`); `None` when the importer defined none.
    fn set_stop_time(&mut self, stop: Option<f64>) -> Result<(), SlaveError> {
        self.stop_time = checked_stop_time(stop, self.start_time)?;
        Ok(())
    }

    /// The communication time: the start time plus the simulator's (none before it is built
    /// for the current parameters).
    fn time(&self) -> f64 {
        match &self.simulator {
            Some(sim) if !self.dirty => self.start_time + sim.time(),
            _ => self.start_time,
        }
    }

    /// Leaves initialization mode: applies the parameters, builds and initializes the simulator.
    /// Returns its remarks, each with its status: Warning for the simulator's warnings (an
    /// initial state that did not settle, a step long for the highest mode an explicit
    /// `solver.modes` or `solver.max_frequency` retains), Ok for information (more
    /// `solver.modes` than the model has: all are retained, as asked).
    fn exit_initialization(&mut self) -> Result<Vec<(Status, String)>, SlaveError> {
        let modes = self.param_value(&Param::Modes);
        let sim = self.ensure_simulator()?;
        let mut remarks: Vec<(Status, String)> = sim
            .warnings()
            .iter()
            .map(|w| (Status::Warning, w.clone()))
            .collect();
        let available = sim.assembly().reduced_dim;
        if modes > available as f64 {
            remarks.push((
                Status::Ok,
                format!(
                    "solver.modes = {modes} exceeds the {available} modes of the model: all \
                     {available} are retained"
                ),
            ));
        }
        self.reported = sim.warnings().to_vec();
        self.initialized = true;
        Ok(remarks)
    }

    /// The simulator's warnings not given to the importer yet: those a step raised (a new
    /// configuration's basis whose highest mode is too fast for the step).
    fn take_warnings(&mut self) -> Vec<String> {
        let Some(sim) = self.simulator.as_ref() else {
            return Vec::new();
        };
        let new: Vec<String> = sim
            .warnings()
            .iter()
            .filter(|w| !self.reported.contains(w))
            .cloned()
            .collect();
        self.reported.extend(new.iter().cloned());
        new
    }

    /// Reads variables of type `ty` into `out` (one per value reference). The speeds among
    /// them come from one product with the simulator's basis ([`Simulator::speeds`]).
    fn get(&mut self, vrs: &[u32], out: &mut [f64], ty: VarType) -> Result<(), SlaveError> {
        let n = vrs.len().min(out.len());
        let mut dofs = std::mem::take(&mut self.speed_dofs);
        dofs.clear();
        for &vr in &vrs[..n] {
            if let Binding::Speed(d) | Binding::Velocity(d) = variable(&self.table, vr, ty)?.binding
            {
                dofs.push(NodeId(d));
            }
        }
        let mut speeds = std::mem::take(&mut self.speeds);
        speeds.resize(dofs.len(), 0.0);
        let computed = if dofs.is_empty() {
            Ok(())
        } else {
            self.ensure_simulator()
                .map(|e| e.speeds(&dofs, &mut speeds))
        };
        self.speed_dofs = dofs;
        computed?;
        let mut next_speed = speeds.iter();
        for (&vr, o) in vrs[..n].iter().zip(out.iter_mut()) {
            *o = match variable(&self.table, vr, ty)?.binding {
                Binding::Time => self.time(),
                Binding::Speed(_) | Binding::Velocity(_) => {
                    next_speed.next().copied().unwrap_or(f64::NAN)
                }
                Binding::Angle(d) => self.ensure_simulator()?.angle(NodeId(d)),
                Binding::Torque(e) => self.ensure_simulator()?.element_output(ElementId(e)),
                // Inputs and parameters as set (the engine FMU's bindings are not in a
                // driveline's table).
                _ => self.values[vr as usize],
            };
        }
        self.speeds = speeds;
        Ok(())
    }

    /// Sets variables of type `ty` (inputs any time, parameters before initialization only).
    /// Nothing is changed when any value is refused.
    fn set(&mut self, vrs: &[u32], values: &[f64], ty: VarType) -> Result<(), SlaveError> {
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = variable(&self.table, vr, ty)?;
            check_settable(v, x, self.initialized)?;
            let range = match &v.binding {
                Binding::Param(Param::Step) if !(MIN_STEP..=MAX_STEP).contains(&x) => {
                    Some("must be a positive step from 1e-8 s to 1 s")
                }
                Binding::Param(Param::Modes) if x < 0.0 => {
                    Some("must be 0 (no count limit) or a number of modes")
                }
                Binding::Param(Param::MaxFrequency) if x < 0.0 => {
                    Some("must be 0 (the default limit) or a positive frequency in Hz")
                }
                Binding::Param(Param::ModalDamping) if !(0.0..1.0).contains(&x) => {
                    Some("must be in [0, 1)")
                }
                Binding::Throttle if !(0.0..=1.0).contains(&x) => {
                    Some("must be in [0, 1] (0: idle, 1: full load)")
                }
                _ => None,
            };
            if let Some(reason) = range {
                return Err(SlaveError::BadParameter {
                    name: v.name.clone(),
                    value: x,
                    reason,
                });
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            // A parameter, or the input before initialization (the initial state is the
            // quasi-static one under it), changed: the simulator is built again when next needed.
            let causality = self.table.variables[vr as usize].causality;
            if (causality == Causality::Parameter
                || (causality == Causality::Input && !self.initialized))
                && self.values[vr as usize] != x
            {
                self.dirty = true;
            }
            self.values[vr as usize] = x;
        }
        Ok(())
    }

    /// Sets time derivatives of inputs for the next communication step (FMI 2
    /// `fmi2SetRealInputDerivatives`): `orders[k]` (1 or 2) of `vrs[k]` to `values[k]`. They
    /// expand the input about the step's start, `u + u' s + u'' s²/2` (the throttle clamped to
    /// [0, 1]), evaluated at the end of every internal step; the step after them clears them.
    /// Nothing is changed when any is refused.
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
            let input = match v.binding {
                Binding::EngineTorque => 0,
                Binding::Throttle => 1,
                Binding::PortLoad(j) => 2 + j,
                _ => {
                    return Err(SlaveError::NotSettable {
                        name: v.name.clone(),
                        vr,
                        when: "as a derivative (only inputs have derivatives)",
                    });
                }
            };
            if !(1..=MAX_INPUT_DERIVATIVE_ORDER).contains(&order) {
                return Err(SlaveError::BadArgument(format!(
                    "variable '{}': derivative order {order}: this FMU interpolates its inputs \
                     with derivatives of order 1 to {MAX_INPUT_DERIVATIVE_ORDER}",
                    v.name
                )));
            }
            if !x.is_finite() {
                return Err(SlaveError::NotFinite {
                    name: format!("derivative of order {order} of '{}'", v.name),
                    value: x,
                });
            }
            updates.push((input, order as usize - 1, x));
        }
        for (input, order, x) in updates {
            self.input_derivatives[input][order] = x;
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

    /// Advances from `t` by `h` (see the module documentation for the step rules).
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        let now = self.time();
        let internal = self.step();
        let (full, rest) = split_step(now, t, h, Some(internal), self.stop_time)?;
        let torque = self.values[1];
        let inputs = self.expansions();
        for (((u, l), &vr), d) in self
            .port_expansions
            .iter_mut()
            .zip(self.port_loads.iter_mut())
            .zip(&self.port_vrs)
            .zip(&self.input_derivatives[2..])
        {
            *u = [self.values[vr], d[0], d[1]];
            *l = self.values[vr];
        }
        let sim = self
            .simulator
            .as_mut()
            .expect("initialized slaves have a simulator");
        let from = sim.time();
        let law = Self::input_law(self.engine.as_ref(), inputs, from);
        let ports = PortInputs {
            from,
            expansions: &self.port_expansions,
        };
        // The inputs at the step's end, where the next step continues when they are set again.
        let at_end = [expand(&inputs[0], h), expand(&inputs[1], h)];
        let inputs_changed = self.law_inputs.map(|x| x.map(f64::to_bits))
            != Some([inputs[0][0], inputs[1][0]].map(f64::to_bits));
        sim.snapshot_into(&mut self.rollback);
        let mut failure = None;
        // The ports' loads as set at this communication point (the accelerations jump with
        // them where they changed).
        if let Err(source) = sim.set_port_loads(&self.port_loads) {
            failure = Some((0.0, source));
        }
        if failure.is_none()
            && let Some(law) = &law
            && inputs_changed
        {
            // The inputs changed at this communication point: the torque at its start is the
            // law's at the new inputs.
            let input = sim.assembly().input_node();
            if let Err(source) =
                sim.set_torque(law.torque(from, sim.angle(input), sim.speed(input)))
            {
                failure = Some((0.0, source));
            }
        }
        for k in 0..full {
            if failure.is_some() {
                break;
            }
            if let Err(source) = sim.step_loaded(torque_input(&law, torque), &ports, internal) {
                failure = Some((k as f64 * internal, source));
            }
        }
        if failure.is_none()
            && rest > 0.0
            && let Err(source) = sim.step_loaded(torque_input(&law, torque), &ports, rest)
        {
            failure = Some((full as f64 * internal, source));
        }
        if failure.is_none()
            && let Some(value) = sim.non_finite_state()
        {
            failure = Some((
                h,
                TransientError::NotFinite {
                    what: "the state at the end of the step (an input far out of range?)",
                    value,
                },
            ));
        }
        let Some((offset, source)) = failure else {
            self.law_inputs = Some(at_end);
            self.input_derivatives
                .iter_mut()
                .for_each(|d| *d = [0.0; 2]);
            return Ok(());
        };
        sim.restore(&self.rollback)?;
        Err(SlaveError::StepFailed {
            at: now + offset,
            kept: now,
            source: Box::new(source),
        })
    }

    /// Captures the state; the driveline's part: the inputs the torque was computed at (NaN
    /// for none), the input derivatives, and the simulator's state (a flag, its length and
    /// its bytes; none while parameters changed since it was built).
    fn snapshot(&self) -> SlaveState {
        let mut w = Writer::new();
        for x in self.law_inputs.unwrap_or([f64::NAN; 2]) {
            w.f64(x);
        }
        for &x in self.input_derivatives.as_flattened() {
            w.f64(x);
        }
        let simulator = self.simulator.as_ref().filter(|_| !self.dirty);
        w.flag(simulator.is_some());
        if let Some(sim) = simulator {
            sim.snapshot().write(&mut w);
        }
        SlaveState::of_unit(
            Kind::DrivelineFmu,
            self.values.clone(),
            self.start_time,
            self.initialized,
            w.into_payload(),
        )
    }

    /// Restores a captured state (rebuilding the simulator when its parameters differ).
    fn restore(&mut self, s: &SlaveState) -> Result<(), SlaveError> {
        let mut r = s.unit_part(Kind::DrivelineFmu, self.values.len())?;
        let law_inputs = Some([r.f64()?, r.f64()?]).filter(|x| !x[0].is_nan());
        let mut input_derivatives = vec![[0.0; 2]; self.input_derivatives.len()];
        for d in input_derivatives.as_flattened_mut() {
            *d = r.f64()?;
        }
        if input_derivatives
            .as_flattened()
            .iter()
            .any(|x| !x.is_finite())
        {
            return Err(SlaveError::BadState("input derivatives not finite".into()));
        }
        let simulator = if r.flag()? {
            Some(SimulatorState::read(&mut r)?)
        } else {
            None
        };
        r.finish()?;
        let params_differ = s.parameters_differ(&self.table, &self.values);
        self.values.clone_from(&s.values);
        if params_differ {
            self.dirty = true;
        }
        self.start_time = s.start_time;
        match &simulator {
            Some(e) => {
                self.ensure_simulator()?.restore(e)?;
                self.initialized = s.initialized;
                self.law_inputs = law_inputs;
                self.input_derivatives = input_derivatives;
            }
            None => {
                self.simulator = None;
                self.dirty = true;
                self.initialized = false;
            }
        }
        Ok(())
    }

    /// True once initialization mode has been left (a simulator state exists).
    fn is_initialized(&self) -> bool {
        self.initialized
    }
}
