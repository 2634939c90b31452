//! Scenario files (`driveline-scenario/1`, TOML): duration, step, output spacing, initial
//! speed, solver choice and the engine torque (mean torque, constant or tabulated, plus engine
//! orders at the crank angle), and which measurement the summary reports.
//!
//! Extensions of the DESIGN.md format: `model` (model file relative to the scenario, used when
//! the command line names none), `max_frequency`, `modal_damping` as a list (one ratio per
//! elastic mode), `[excitation] mean_torque_file` (CSV of time, torque) and `[summary]`.

use super::{PortLaw, SolverKind, SolverOptions};
use crate::engine::Engine;
use crate::model::{Model, NodeKind};
use serde::Deserialize;
use std::path::PathBuf;

/// Shortest internal step, s: below it a second takes more than 10^8 steps.
pub const MIN_STEP: f64 = 1e-8;
/// Longest internal step, s: above it no driveline mode is resolved.
pub const MAX_STEP: f64 = 1.0;

/// A scenario file that cannot be read or is not valid; each names the file and the field.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: cannot read the scenario file: {cause}")]
    Io {
        /// Scenario file.
        file: String,
        /// The I/O error (in the message, not a source: a chain of causes would repeat it).
        cause: std::io::Error,
    },
    /// Not valid TOML, a wrong value type, a missing or an unknown field.
    #[error("{file}: {message}")]
    Syntax {
        /// Scenario file.
        file: String,
        /// Parser message (names the field).
        message: String,
    },
    /// A field holds a value that is not allowed.
    #[error("{file}: field '{field}': {reason}")]
    Invalid {
        /// Scenario file.
        file: String,
        /// Field name (dotted for tables: `excitation.node`).
        field: String,
        /// What is wrong.
        reason: String,
    },
}

/// A quantity against time (the mean engine torque, the throttle): constant or a table of
/// (time s, value), linearly interpolated and held constant outside the table.
#[derive(Debug, Clone, PartialEq)]
pub enum Schedule {
    /// Constant value.
    Constant(f64),
    /// (time, value) rows, times strictly increasing.
    Table(Vec<(f64, f64)>),
}

impl Schedule {
    /// The value at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Schedule::Constant(c) => *c,
            Schedule::Table(rows) => {
                let first = rows[0];
                let last = rows[rows.len() - 1];
                if t <= first.0 {
                    return first.1;
                }
                if t >= last.0 {
                    return last.1;
                }
                let i = rows.partition_point(|r| r.0 <= t);
                let (a, b) = (rows[i - 1], rows[i]);
                a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
            }
        }
    }

    /// Time after which the value no longer changes (0 for a constant).
    pub fn settled_after(&self) -> f64 {
        match self {
            Schedule::Constant(_) => 0.0,
            Schedule::Table(rows) => rows[rows.len() - 1].0,
        }
    }
}

/// The crank-angle-resolved engine as excitation ([`crate::engine`]): its torque at the input
/// node's angle and speed, at the throttle of the time.
#[derive(Debug, Clone)]
pub struct EngineDrive {
    /// The engine file, for messages.
    pub file: PathBuf,
    /// The engine.
    pub engine: Engine,
    /// Throttle in [0, 1].
    pub throttle: Schedule,
}

impl PartialEq for EngineDrive {
    fn eq(&self, other: &Self) -> bool {
        self.file == other.file
            && self.engine.spec() == other.engine.spec()
            && self.throttle == other.throttle
    }
}

impl EngineDrive {
    /// The engine's torque at time `t`, crank angle `angle` and speed `speed`.
    pub fn torque(&self, t: f64, angle: f64, speed: f64) -> f64 {
        let point = self.engine.operating_point(self.throttle.at(t), true);
        self.engine.torque(&point, angle, speed).total
    }

    /// The engine's mean torque at time `t` and a constant speed (its cycle, 1° samples).
    pub fn mean_torque(&self, t: f64, speed: f64) -> f64 {
        let point = self.engine.operating_point(self.throttle.at(t), true);
        self.engine.mean_torque(&point, speed, 1.0)
    }
}

/// One engine order: `amplitude sin(order crank_angle + phase)`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineOrder {
    /// Order (multiple of the crank speed); 2 is the firing order of a four-cylinder engine.
    pub order: f64,
    /// Amplitude, N·m.
    pub amplitude: f64,
    /// Phase, rad.
    #[serde(default)]
    pub phase: f64,
}

/// The engine torque law.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// Node where the torque acts (None: the model's input node).
    pub node: Option<String>,
    /// Mean torque (with an engine: a torque added to the engine's).
    pub mean: Schedule,
    /// Engine orders.
    pub orders: Vec<EngineOrder>,
    /// The engine model.
    pub engine: Option<EngineDrive>,
}

impl Excitation {
    /// Mean torque at time `t` (without the engine's).
    pub fn mean_at(&self, t: f64) -> f64 {
        self.mean.at(t)
    }

    /// The torque about which the driveline starts (t = 0), at the crank speed `speed`:
    /// the mean torque, with an engine's cycle mean (its initial state is quasi-static under
    /// the engine's mean, not under the torque of one crank angle).
    pub fn initial_mean(&self, speed: f64) -> f64 {
        self.mean_at(0.0)
            + self
                .engine
                .as_ref()
                .map_or(0.0, |e| e.mean_torque(0.0, speed))
    }

    /// Engine torque at time `t`, crank angle `angle` (rad) and crank speed `speed` (rad/s):
    /// mean plus orders plus the engine model's.
    pub fn torque(&self, t: f64, angle: f64, speed: f64) -> f64 {
        self.mean_at(t)
            + self
                .orders
                .iter()
                .map(|o| o.amplitude * (o.order * angle + o.phase).sin())
                .sum::<f64>()
            + self
                .engine
                .as_ref()
                .map_or(0.0, |e| e.torque(t, angle, speed))
    }

    /// The largest magnitude the torque can have at time `t`: the mean's plus every order's
    /// amplitude, plus the engine's peak gas torque.
    fn magnitude_at(&self, t: f64) -> f64 {
        self.mean_at(t).abs()
            + self.orders.iter().map(|o| o.amplitude.abs()).sum::<f64>()
            + self.engine.as_ref().map_or(0.0, |e| {
                let point = e.engine.operating_point(e.throttle.at(t), true);
                e.engine.torque_scale(&point)
            })
    }

    /// Time after which the mean torque (and the throttle) no longer change (0 for
    /// constants).
    pub fn settled_after(&self) -> f64 {
        let throttle = self
            .engine
            .as_ref()
            .map_or(0.0, |e| e.throttle.settled_after());
        self.mean.settled_after().max(throttle)
    }
}

impl super::TorqueLaw for Excitation {
    fn torque(&self, t: f64, angle: f64, speed: f64) -> f64 {
        Excitation::torque(self, t, angle, speed)
    }

    fn magnitude(&self, t: f64) -> f64 {
        self.magnitude_at(t)
    }

    fn depends_on_state(&self) -> bool {
        !self.orders.is_empty() || self.engine.is_some()
    }
}

/// Which measurement the summary reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SummaryKind {
    /// Only the general figures.
    None,
    /// Surging: frequency of the oscillation of a node's speed vs the first elastic mode.
    Surging,
    /// Run-up / back-out / disengagement: speeds at the phase boundaries.
    Backout,
    /// Idle rattle: impacts per second and largest impact force of each backlash mesh.
    Rattle,
}

/// The `[summary]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Measurement.
    pub kind: SummaryKind,
    /// Nodes whose speed is measured (surging: the first; default: the input node).
    pub nodes: Vec<String>,
    /// Start of the measurement window, s (default: when the mean torque settles).
    pub from: Option<f64>,
    /// Phase boundaries, s (back-out).
    pub times: Vec<f64>,
}

/// Modal damping of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub enum ModalDamping {
    /// One ratio for every elastic mode.
    Uniform(f64),
    /// One ratio per elastic mode in ascending frequency (the last repeats).
    PerMode(Vec<f64>),
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Where it came from, for messages.
    pub file: String,
    /// Model file named by the scenario (resolved against the scenario's directory).
    pub model: Option<PathBuf>,
    /// Simulated time, s.
    pub duration: f64,
    /// Internal step, s.
    pub step: f64,
    /// CSV row spacing, s (a multiple of `step`).
    pub output_interval: f64,
    /// Engine speed at t = 0, rpm.
    pub initial_rpm: f64,
    /// Angle of the input node (the crank) at t = 0, rad: the reference of the orders' phases.
    pub initial_angle: f64,
    /// Solver (None: pseudo-modal unless the command line says otherwise).
    pub solver: Option<SolverKind>,
    /// Retained modes.
    pub modes: Option<usize>,
    /// Retain modes up to this frequency, Hz.
    pub max_frequency: Option<f64>,
    /// Modal damping.
    pub modal_damping: ModalDamping,
    /// Engine torque.
    pub excitation: Excitation,
    /// Summary measurement.
    pub summary: Summary,
    /// Loads at the model's ports (`[[port]]`; a port not listed carries none).
    pub ports: Vec<PortLoad>,
}

/// The load at one of the model's ports over the run.
#[derive(Debug, Clone, PartialEq)]
pub struct PortLoad {
    /// The port's node.
    pub node: String,
    /// Its load, N·m (rotation) or N (translation).
    pub load: Schedule,
}

/// The ports' loads of a scenario, in the model's port order, as a [`PortLaw`].
#[derive(Debug, Clone, PartialEq)]
pub struct PortSchedules(pub Vec<Schedule>);

impl PortLaw for PortSchedules {
    fn loads(&self, t: f64, out: &mut [f64]) {
        for (o, s) in out.iter_mut().zip(&self.0) {
            *o = s.at(t);
        }
    }
}

impl Scenario {
    /// Checks the node names against a model, and returns the model with its input set to the
    /// excitation node (with an engine, that node carries the reciprocating masses' mean
    /// inertia too).
    pub fn apply_to(&self, model: &Model) -> Result<Model, ScenarioError> {
        let invalid = |field: &str, reason: String| ScenarioError::Invalid {
            file: self.file.clone(),
            field: field.to_string(),
            reason,
        };
        let mut model = model.clone();
        if let Some(name) = &self.excitation.node {
            let i = model.node_index(name).ok_or_else(|| {
                invalid(
                    "excitation.node",
                    format!("model '{}' has no node '{name}'", model.name),
                )
            })?;
            if model.nodes[i].kind != NodeKind::Rotation {
                return Err(invalid(
                    "excitation.node",
                    format!(
                        "node '{name}' is a translation node; the engine torque needs a rotation node"
                    ),
                ));
            }
            model.input = i;
        }
        if let (Some(named), None) = (&model.engine, &self.excitation.engine) {
            return Err(invalid(
                "excitation.engine",
                format!(
                    "model '{}' names the engine '{named}' (its FMU carries it); a scenario \
                     runs the engine it names itself: set excitation.engine (and throttle)",
                    model.name
                ),
            ));
        }
        if let Some(drive) = &self.excitation.engine {
            drive.engine.add_reciprocating_inertia(&mut model);
        }
        for (i, port) in self.ports.iter().enumerate() {
            let named = model
                .ports
                .iter()
                .any(|&p| model.nodes[p].name == port.node);
            if !named {
                let ports: Vec<&str> = model
                    .ports
                    .iter()
                    .map(|&p| model.nodes[p].name.as_str())
                    .collect();
                return Err(invalid(
                    &format!("port[{}].node", i + 1),
                    format!(
                        "'{}' is not a port of model '{}' (its ports: {})",
                        port.node,
                        model.name,
                        if ports.is_empty() {
                            "none".to_string()
                        } else {
                            ports.join(", ")
                        }
                    ),
                ));
            }
        }
        for name in &self.summary.nodes {
            if model.node_index(name).is_none() {
                return Err(invalid(
                    "summary.nodes",
                    format!("model '{}' has no node '{name}'", model.name),
                ));
            }
        }
        Ok(model)
    }

    /// The ports' loads in `model`'s port order (checked by [`Scenario::apply_to`]; a port
    /// the scenario does not load carries none).
    pub fn port_schedules(&self, model: &Model) -> PortSchedules {
        PortSchedules(
            model
                .ports
                .iter()
                .map(|&p| {
                    self.ports
                        .iter()
                        .find(|l| l.node == model.nodes[p].name)
                        .map_or(Schedule::Constant(0.0), |l| l.load.clone())
                })
                .collect(),
        )
    }

    /// Solver options of the scenario (the command line may override them); the retained
    /// modes by [`SolverOptions::retaining`] (neither `modes` nor `max_frequency`: the modes
    /// up to `1 / (10 step)`, as the FMU's default).
    pub fn solver_options(&self) -> SolverOptions {
        let defaults = SolverOptions::default();
        SolverOptions {
            solver: self.solver.unwrap_or(defaults.solver),
            step: self.step,
            modal_damping: match &self.modal_damping {
                ModalDamping::Uniform(z) => *z,
                ModalDamping::PerMode(list) => *list.last().expect("non-empty list"),
            },
            ..defaults
        }
        .retaining(self.modes, self.max_frequency)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_interpolates_and_holds_its_ends() {
        let e = Excitation {
            node: None,
            mean: Schedule::Table(vec![(0.0, 10.0), (1.0, 30.0), (2.0, 30.0)]),
            orders: vec![EngineOrder {
                order: 2.0,
                amplitude: 5.0,
                phase: 0.0,
            }],
            engine: None,
        };
        assert_eq!(e.mean_at(-1.0), 10.0);
        assert!((e.mean_at(0.25) - 15.0).abs() < 1e-12);
        assert_eq!(e.mean_at(5.0), 30.0);
        let angle = std::f64::consts::PI / 4.0;
        assert!((e.torque(0.5, angle, 100.0) - 25.0).abs() < 1e-12);
    }
}
