//! Transient response of the non-linear driveline: pseudo-modal Newmark integration with
//! switching bases (paper eq. 13-14) and a full-coordinate reference integrator.
//!
//! Both integrators use the average-acceleration Newmark scheme on the piecewise-linear system of
//! the current [`Configuration`] plus the smooth forces beyond its linear piece (clutch dry
//! friction, constant drag, road load), which depend only on velocities. The implicit equation
//! of a step is solved by an exact Newton method reduced to the `p` measures those forces act on
//! (Schur complement of the precomputed Newmark operator), so a step costs a few
//! matrix-vector products. When a clutch stage or a mesh contact changes inside a step, the
//! crossing time is located on the cubic Hermite interpolant of the measure, the step is cut
//! there, the state is carried to the basis of the new configuration (M-orthogonal projection,
//! bases cached by configuration) and the step is finished.
//!
//! Files: this one the simulator's public face; `step` the Newmark step and the crossing
//! inside it; `switching` what a crossing does; `basis` the data of a configuration and its
//! Newmark operator; `measures` the smooth forces' solver; `dense` the small kernels.
#![forbid(unsafe_code)]
// Index loops mirror the matrix equations of the Newmark step over several arrays at once.
#![allow(clippy::needless_range_loop)]

mod basis;
mod dense;
mod initial;
mod measures;
pub mod run;
pub mod scenario;
mod state;
mod step;
pub mod summary;
mod switching;

pub use run::{Oscillation, Recording, RunError, RunOutput, cycle_mean, oscillation, run};
pub use scenario::{
    EngineDrive, EngineOrder, Excitation, ModalDamping, PortLoad, PortSchedules, Scenario,
    ScenarioError, Schedule, Summary, SummaryKind,
};

pub use state::SimulatorState;
use step::CrossingGuard;
pub use step::{PortLaw, TorqueInput, TorqueLaw};
pub use summary::RunSummary;
use switching::mechanical_energy;

use crate::assembly::{Assembly, AssemblyError, CouplingId, ElementId, LawSpec, NodeId};
use crate::laws::{self, Configuration, State};
use crate::model::Model;
use basis::{Basis, Coordinates, Operator, Retained, SmoothSource};
use dense::{all_finite, dot, matvec, matvec_t};
use std::collections::HashMap;

/// Which integrator to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolverKind {
    /// Newmark in the basis of the lowest modes of the current configuration (eq. 13-14).
    PseudoModal,
    /// Newmark in all reduced coordinates (reference).
    Full,
}

/// Options of a transient simulation.
///
/// The pseudo-modal basis of a configuration keeps the lowest modes within both limits that
/// are set (neither set: every mode), plus the static-correction modes of its closed contacts
/// (those that carry the contact's flexibility; above the limits where they lie there). The
/// front ends (scenario file, FMU parameters, command line) set the limits through
/// [`SolverOptions::retaining`], which defines the default.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverOptions {
    /// Integrator.
    pub solver: SolverKind,
    /// Internal time step, s.
    pub step: f64,
    /// Number of retained modes (pseudo-modal; rigid-body modes included); None: no count limit.
    pub modes: Option<usize>,
    /// Retain the modes up to this frequency, Hz (pseudo-modal; with `modes`, both limits);
    /// None: no frequency limit.
    pub max_frequency_hz: Option<f64>,
    /// Damping ratio on every elastic mode (rigid-body modes undamped).
    pub modal_damping: f64,
}

/// Internal steps per period of the highest mode a step resolves: the default frequency limit
/// is `1 / (STEPS_PER_PERIOD step)`, and a basis that keeps a mode above it (by an explicit
/// choice) or the full solver with one gets a warning (the Newmark scheme elongates the
/// period of a mode with fewer steps per period: about 3 % at ten).
pub const STEPS_PER_PERIOD: f64 = 10.0;

/// The default frequency limit of the retained modes at internal step `step`, Hz:
/// `1 / (`[`STEPS_PER_PERIOD`]` step)` (1000 Hz at 1e-4 s).
pub fn default_max_frequency_hz(step: f64) -> f64 {
    1.0 / (STEPS_PER_PERIOD * step)
}

impl SolverOptions {
    /// These options with the retention limits a user set: neither, the default (every mode
    /// up to [`default_max_frequency_hz`] of `self.step`); a count or a frequency alone, that
    /// limit alone (an explicit count replaces the default frequency limit); both, both.
    pub fn retaining(self, modes: Option<usize>, max_frequency_hz: Option<f64>) -> SolverOptions {
        let max_frequency_hz = match (modes, max_frequency_hz) {
            (None, None) => Some(default_max_frequency_hz(self.step)),
            (_, f) => f,
        };
        SolverOptions {
            modes,
            max_frequency_hz,
            ..self
        }
    }
}

impl Default for SolverOptions {
    /// Pseudo-modal, step 1e-4 s, the modes up to 1000 Hz (the default limit of that step,
    /// [`SolverOptions::retaining`]; it stays 1000 Hz when only `step` is changed after),
    /// 6 % modal damping (the paper's value, 5.1.2).
    fn default() -> SolverOptions {
        SolverOptions {
            solver: SolverKind::PseudoModal,
            step: 1e-4,
            modes: None,
            max_frequency_hz: None,
            modal_damping: 0.06,
        }
        .retaining(None, None)
    }
}

/// Errors of the transient layer.
#[derive(Debug, thiserror::Error)]
pub enum TransientError {
    /// The model does not assemble.
    #[error(transparent)]
    Assembly(#[from] AssemblyError),
    /// The eigen solution of a configuration failed.
    #[error(transparent)]
    Modal(#[from] crate::modal::ModalError),
    /// An option is out of range.
    #[error("solver option '{field}': {reason}")]
    Option {
        /// Option name.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// An input value is NaN or infinite.
    #[error("{what} is not finite ({value})")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A port load is NaN or infinite.
    #[error("the load at port '{port}' is not finite ({value})")]
    PortLoadNotFinite {
        /// The port's node.
        port: String,
        /// The value.
        value: f64,
    },
    /// Port loads given for another number of ports.
    #[error("{given} port loads given; the model has {ports} ports")]
    PortCount {
        /// How many were given.
        given: usize,
        /// The model's ports.
        ports: usize,
    },
    /// `step` was called before `initialize`.
    #[error("the simulator is not initialized (call initialize first)")]
    NotInitialized,
    /// A shortened step that is not in `(0, step]`.
    #[error("a step of {length} s: must be positive and at most the internal step {step} s")]
    BadStepLength {
        /// The length asked for.
        length: f64,
        /// The internal step.
        step: f64,
    },
    /// The Newmark operator is singular.
    #[error("the Newmark operator of step {step} s is not positive definite")]
    Singular {
        /// Step length.
        step: f64,
    },
    /// The reduced mass matrix (of the full-coordinate solver) is not positive definite.
    #[error(
        "the mass matrix is not positive definite at the coordinate of node '{node}': its inertia \
         (or mass) is zero or cancelled by the couplings' rigid links"
    )]
    SingularMass {
        /// The node whose reduced coordinate the Cholesky factorization failed at.
        node: String,
    },
    /// More velocity-dependent forces than a step carries.
    #[error(
        "the model has {count} smooth forces (clutch frictions, constant drags, road loads); a \
         transient step carries at most {limit}"
    )]
    TooManySmoothForces {
        /// Smooth forces of the model.
        count: usize,
        /// The most a step carries.
        limit: usize,
    },
    /// The Newton iteration of a step did not converge.
    #[error("the Newton iteration did not converge at t = {time} s")]
    NoConvergence {
        /// Time of the step.
        time: f64,
    },
    /// The engine torque at a step's end and the crank angle and speed it gives there did not
    /// agree within the iteration's bound (an excitation too steep in the crank's state for the
    /// step).
    #[error(
        "the engine torque at t = {time} s did not converge with the crank angle and speed it \
         depends on (residual {residual} N·m after {iterations} iterations): the excitation \
         changes too steeply with them for the step"
    )]
    ExcitationNoConvergence {
        /// End time of the step.
        time: f64,
        /// The last difference between the torque used and the torque at the angle reached.
        residual: f64,
        /// Iterations taken.
        iterations: usize,
    },
    /// A coupling changes its state more often within one internal step than a solution can
    /// (a chattering contact the integrator cannot resolve).
    #[error(
        "element '{element}' changed its state {switches} times within one internal step at \
         t = {time} s: the solution cannot advance (a chattering contact)"
    )]
    Chatter {
        /// The element of the coupling that switched last.
        element: String,
        /// Switches in the step.
        switches: usize,
        /// Start of the step, s.
        time: f64,
    },
    /// A state buffer is corrupt or belongs to another simulator.
    #[error("simulator state: {0}")]
    State(String),
}

impl From<crate::snapshot::SnapshotError> for TransientError {
    fn from(e: crate::snapshot::SnapshotError) -> TransientError {
        TransientError::State(e.0)
    }
}

/// Energy bookkeeping of a run (J), for verification.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergyBalance {
    /// Work done by the engine torque since `initialize`.
    pub engine_work: f64,
    /// Work done by the ports' loads since `initialize`.
    pub port_work: f64,
    /// Kinetic energy now.
    pub kinetic: f64,
    /// Strain energy of every coupling now (piecewise characteristics, preloads included).
    pub strain: f64,
    /// Dissipated by element dampers.
    pub viscous: f64,
    /// Dissipated by modal damping.
    pub modal: f64,
    /// Dissipated by clutch dry friction (hysteresis).
    pub hysteresis: f64,
    /// Dissipated by constant drag torques.
    pub drag: f64,
    /// Dissipated by road load.
    pub road_load: f64,
}

impl EnergyBalance {
    /// `engine_work + port_work - (kinetic + strain + dissipated)` relative to the initial
    /// energy state.
    pub fn residual(&self, initial: &EnergyBalance) -> f64 {
        self.engine_work + self.port_work
            - (self.kinetic - initial.kinetic)
            - (self.strain - initial.strain)
            - self.viscous
            - self.modal
            - self.hysteresis
            - self.drag
            - self.road_load
    }
}

/// Largest number of reduced coordinates of a transient simulation: its work space holds dense
/// n × n matrices (measured on a shaft chain of 2 001 coordinates: 103 MB pseudo-modal, 447 MB
/// with the full solver, so about 1.6 GB and 7.2 GB at the bound).
pub const MAX_TRANSIENT_COORDINATES: usize = 8_000;

/// Most configuration switches inside one step: beyond them the step fails
/// ([`TransientError::Chatter`]).
const MAX_SWITCHES_PER_STEP: usize = 64;

/// A clutch damper held at zero deflection ([`laws::ClutchSide::Held`]).
const HELD: State = State::Clutch(laws::ClutchState {
    side: laws::ClutchSide::Held,
    stage: 0,
});

/// A transient simulation of one model. It owns its assembly and the cache of bases; all
/// workspaces of a step are allocated in [`Simulator::new`] (a basis is built, and allocates,
/// the first time its configuration is entered).
#[derive(Debug)]
pub struct Simulator {
    assembly: Assembly,
    options: SolverOptions,
    mode_damping: Vec<f64>,
    sources: Vec<(SmoothSource, Vec<f64>)>,
    switching: Vec<usize>,
    bases: Vec<Basis>,
    /// Basis index by configuration (foldhash: a switch looks its configuration up, and the
    /// standard SipHash of a dozen coupling states cost more than the lookup's other work).
    lookup: HashMap<Configuration, usize, foldhash::fast::FixedState>,
    key: Configuration,
    current: usize,
    initialized: bool,
    steps: u64,
    /// The time taken by shortened steps ([`Simulator::step_by`]) since `initialize`, s.
    partial_time: f64,
    torque: f64,
    /// The ports' loads at the current time (N·m or N, in the model's port order).
    port_loads: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    g: Vec<f64>,
    ws: Workspace,
    scratch_op: Operator,
    switches: u64,
    warnings: Vec<String>,
    track_energy: bool,
    energy: EnergyBalance,
    /// The linearization of the smooth forces the last step ended with, `[w_a; g'(w_a);
    /// g(w_a)]` (the measures' rates where the laws were last evaluated, the slopes and forces
    /// there), and the rates of the last three steps `[w_k; w_k-1; w_k-2]`: the Newton
    /// predictor of the next step ([`measures::PREDICTOR`]` p` values), also across a switch of
    /// basis (the measures are physical; the new configuration's laws are evaluated at `w_a`
    /// again); in use once `predicting`.
    predictor: Vec<f64>,
    /// Whether `predictor` holds a step's solution (not after initialization).
    predicting: bool,
    /// The widest instruction set of this processor (detected once, in [`Simulator::new`]).
    arch: pulp::Arch,
    guard: CrossingGuard,
    /// The most switches one step may take ([`MAX_SWITCHES_PER_STEP`]; lowered by tests).
    max_switches: usize,
    /// How many trial steps had their switching measures evaluated (the others were cleared
    /// by the crossing guard).
    measured_ends: u64,
}

/// [`Simulator::speeds_in_place`] for [`pulp::Arch::dispatch`] (as [`Step`]: the product with
/// the basis in AVX2 where the processor has it, the same numbers).
struct Speeds<'a> {
    simulator: &'a mut Simulator,
    dofs: &'a [NodeId],
    out: &'a mut [f64],
}

impl pulp::WithSimd for Speeds<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        self.simulator.speeds_in_place(self.dofs, self.out)
    }
}

#[derive(Debug, Clone)]
struct Workspace {
    /// The state at the end of the trial step (committed by [`Simulator::commit`]).
    q1: Vec<f64>,
    v1: Vec<f64>,
    a1: Vec<f64>,
    g1: Vec<f64>,
    vp: Vec<f64>,
    /// The linear part of the trial step and its smooth-force measures ([`Operator::linear`]).
    lin: Vec<f64>,
    r: Vec<f64>,
    y: Vec<f64>,
    t: Vec<f64>,
    /// Full coordinates of the state before a switch and of its projection.
    x: Vec<f64>,
    xd: Vec<f64>,
    x_projected: Vec<f64>,
    xd_projected: Vec<f64>,
    /// The linearization of the smooth forces the last trial step ended with and its rates
    /// (swapped into the predictor when the step is committed).
    solution: Vec<f64>,
    scratch: Vec<f64>,
    /// The switching couplings' measures at the end of the trial step, and the vector
    /// `[q1; g1; 1; torque; port loads]` that gives them ([`Basis::switch_rows`]).
    ends: Vec<f64>,
    packed: Vec<f64>,
    /// The rounding bounds of the switching measures, then the inverses of the crossing
    /// guard's margins (per switching coupling).
    magnitudes: Vec<f64>,
    energy1: EnergyBalance,
    /// The engine torque and the ports' loads at the end of the trial step.
    torque1: f64,
    port_loads1: Vec<f64>,
}

impl Simulator {
    /// Assembles the model and prepares the workspaces.
    pub fn new(model: &Model, options: SolverOptions) -> Result<Simulator, TransientError> {
        if !(options.step > 0.0 && options.step.is_finite()) {
            return Err(TransientError::Option {
                field: "step",
                reason: format!("must be a positive number of seconds, got {}", options.step),
            });
        }
        if !(options.modal_damping >= 0.0 && options.modal_damping.is_finite()) {
            return Err(TransientError::Option {
                field: "modal_damping",
                reason: format!("must be >= 0, got {}", options.modal_damping),
            });
        }
        if options.modes == Some(0) {
            return Err(TransientError::Option {
                field: "modes",
                reason: "at least one mode must be retained".into(),
            });
        }
        if let Some(f) = options.max_frequency_hz
            && (f.is_nan() || f <= 0.0)
        {
            return Err(TransientError::Option {
                field: "max_frequency",
                reason: format!("must be a positive frequency in Hz, got {f}"),
            });
        }
        let assembly = Assembly::new(model)?;
        assembly.check_size(model, "a transient simulation", MAX_TRANSIENT_COORDINATES)?;
        let n = assembly.reduced_dim;
        let mut sources = Vec::new();
        for (ci, c) in assembly.couplings.iter().enumerate() {
            let smooth = match &c.law {
                LawSpec::Clutch(cl) => cl
                    .drive
                    .iter()
                    .chain(&cl.coast)
                    .any(|s| s.hysteresis != 0.0),
                LawSpec::Drag { constant, .. } => *constant != 0.0,
                _ => false,
            };
            if smooth {
                let s = SmoothSource::Coupling(ci);
                sources.push((s, basis::source_vector(&assembly, s)));
            }
        }
        for (ri, r) in assembly.road_loads.iter().enumerate() {
            if r.rolling != 0.0 || r.aero != 0.0 {
                let s = SmoothSource::Road(ri);
                sources.push((s, basis::source_vector(&assembly, s)));
            }
        }
        let switching: Vec<usize> = assembly
            .couplings
            .iter()
            .enumerate()
            .filter(|(_, c)| matches!(c.law, LawSpec::Clutch(_) | LawSpec::Backlash { .. }))
            .map(|(i, _)| i)
            .collect();
        let p = sources.len();
        if p > measures::MAX_SMOOTH {
            return Err(TransientError::TooManySmoothForces {
                count: p,
                limit: measures::MAX_SMOOTH,
            });
        }
        let key = Configuration::default_for(&assembly);
        let np = assembly.ports.len();
        let v = |len: usize| vec![0.0; len];
        let ws = Workspace {
            q1: v(n),
            // Rows padded as the explicit operator's columns ([`basis::Operator::finish`]).
            v1: v(basis::padded_rows(n)),
            a1: v(n),
            g1: v(p),
            vp: v(n),
            lin: v(basis::padded_rows(n + p)),
            r: v(n),
            y: v(n),
            t: v(n),
            x: v(n),
            xd: v(n),
            x_projected: v(n),
            xd_projected: v(n),
            solution: v(measures::PREDICTOR * p),
            scratch: v(n * n),
            ends: v(basis::padded_rows(switching.len())),
            packed: v(n + p + 2 + np),
            magnitudes: v(basis::padded_rows(switching.len())),
            energy1: EnergyBalance::default(),
            torque1: 0.0,
            port_loads1: v(np),
        };
        let guard = CrossingGuard::new(n + p + 1 + np);
        Ok(Simulator {
            assembly,
            options,
            mode_damping: Vec::new(),
            sources,
            switching,
            bases: Vec::new(),
            lookup: HashMap::default(),
            key,
            current: 0,
            initialized: false,
            steps: 0,
            partial_time: 0.0,
            torque: 0.0,
            port_loads: v(np),
            q: v(n),
            v: v(basis::padded_rows(n)), // swapped with `ws.v1`
            a: v(n),
            g: v(p),
            ws,
            scratch_op: Operator::with_capacity(n, p),
            switches: 0,
            warnings: Vec::new(),
            track_energy: false,
            energy: EnergyBalance::default(),
            predictor: v(measures::PREDICTOR * p),
            predicting: false,
            arch: pulp::Arch::new(),
            guard,
            max_switches: MAX_SWITCHES_PER_STEP,
            measured_ends: 0,
        })
    }

    /// Damping ratios per elastic mode, in ascending order of frequency of each configuration
    /// (modes beyond the list use `modal_damping`). Clears the cache of bases; call it before
    /// [`Simulator::initialize`].
    pub fn set_mode_damping(&mut self, ratios: &[f64]) -> Result<(), TransientError> {
        if let Some(z) = ratios.iter().find(|z| !(**z >= 0.0 && z.is_finite())) {
            return Err(TransientError::Option {
                field: "modal_damping",
                reason: format!("every ratio must be >= 0, got {z}"),
            });
        }
        self.mode_damping = ratios.to_vec();
        self.bases.clear();
        self.lookup.clear();
        self.guard.valid = false;
        self.initialized = false;
        Ok(())
    }

    /// Turns the energy bookkeeping on or off (off by default; it costs about one more
    /// matrix-vector product per step).
    pub fn track_energy(&mut self, on: bool) {
        self.track_energy = on;
    }

    /// Sets t = 0, every node at the rigid-body speed consistent with `initial_rpm` at the
    /// input node, and the deflections of the quasi-static state under `engine_torque`, the
    /// ports' loads ([`Simulator::set_port_loads`]) and the loads at that speed (uniform
    /// acceleration when they do not balance), the input node at angle 0
    /// ([`Simulator::initialize_at`]). Of the rigid-body motions that turn the input at its
    /// speed, the one of least kinetic energy with the ports counted as carrying a large
    /// inertia ([`initial::PORT_INERTIA_WEIGHT`]): the wheels of a driveline cut at its hubs
    /// turn together, as on the road, and other free parts stand still.
    pub fn initialize(
        &mut self,
        initial_rpm: f64,
        engine_torque: f64,
    ) -> Result<(), TransientError> {
        self.initialize_at(initial_rpm, engine_torque, 0.0)
    }

    /// [`Simulator::initialize`] with the input node (the crank) at `initial_angle` (rad): the
    /// reference of the crank angle that engine orders and engine models read; every other
    /// angle follows from the quasi-static deflection relative to it.
    pub fn initialize_at(
        &mut self,
        initial_rpm: f64,
        engine_torque: f64,
        initial_angle: f64,
    ) -> Result<(), TransientError> {
        for (what, value) in [
            ("initial rpm", initial_rpm),
            ("engine torque", engine_torque),
            ("initial angle", initial_angle),
        ] {
            if !value.is_finite() {
                return Err(TransientError::NotFinite { what, value });
            }
        }
        let omega = initial_rpm * std::f64::consts::PI / 30.0;
        let init = initial::quasi_static(
            &self.assembly,
            &self.sources,
            omega,
            engine_torque,
            &self.port_loads,
            initial_angle,
        )?;
        if let Some(w) = &init.warning {
            self.warn(w.clone());
        }
        self.steps = 0;
        self.partial_time = 0.0;
        self.switches = 0;
        self.torque = engine_torque;
        self.predicting = false;
        self.enter(&init.configuration)?;
        self.set_full_state(&init.angles, &init.speeds);
        self.keep_input_angle(&init.angles);
        self.recompute_acceleration();
        self.energy = EnergyBalance::default();
        self.initialized = true;
        Ok(())
    }

    /// Sets the engine torque from now on (the accelerations jump with it), as a step with a
    /// held torque does at its start.
    #[inline]
    pub fn set_torque(&mut self, engine_torque: f64) -> Result<(), TransientError> {
        if !self.initialized {
            return Err(TransientError::NotInitialized);
        }
        if !engine_torque.is_finite() {
            return Err(TransientError::NotFinite {
                what: "engine torque",
                value: engine_torque,
            });
        }
        if engine_torque != self.torque {
            // The equation at the current time with the new torque.
            let b = &self.bases[self.current];
            let change = engine_torque - self.torque;
            for (a, m) in self.a[..b.dim].iter_mut().zip(&b.minv_input) {
                *a += m * change;
            }
            self.torque = engine_torque;
        }
        Ok(())
    }

    /// The engine torque at the current time, N·m.
    pub fn engine_torque(&self) -> f64 {
        self.torque
    }

    /// Sets the ports' loads (N·m at a rotation node, N at a translation node, in the model's
    /// port order) from now on: held by the steps that follow, unless a step takes them from
    /// a [`PortLaw`] ([`Simulator::step_loaded`]). Before [`Simulator::initialize`] they are
    /// the loads its quasi-static state is under; after it the accelerations jump with them.
    pub fn set_port_loads(&mut self, loads: &[f64]) -> Result<(), TransientError> {
        self.check_port_loads(loads)?;
        if self.initialized {
            let b = &self.bases[self.current];
            let d = b.dim;
            for (j, (&new, old)) in loads.iter().zip(&self.port_loads).enumerate() {
                let change = new - old;
                if change != 0.0 {
                    let column = &b.minv_ports[j * d..(j + 1) * d];
                    for (a, m) in self.a[..d].iter_mut().zip(column) {
                        *a += m * change;
                    }
                }
            }
        }
        self.port_loads.copy_from_slice(loads);
        Ok(())
    }

    /// The ports' loads at the current time.
    pub fn port_loads(&self) -> &[f64] {
        &self.port_loads
    }

    /// `loads` when there is one per port and each is finite, else the error naming it.
    fn check_port_loads(&self, loads: &[f64]) -> Result<(), TransientError> {
        if loads.len() != self.port_loads.len() {
            return Err(TransientError::PortCount {
                given: loads.len(),
                ports: self.port_loads.len(),
            });
        }
        match loads.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(j) => Err(TransientError::PortLoadNotFinite {
                port: self.assembly.dofs[self.assembly.ports[j]].name.clone(),
                value: loads[j],
            }),
        }
    }

    /// Simulated time, s.
    #[inline]
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.options.step + self.partial_time
    }

    /// Number of full internal steps taken since `initialize` (shortened ones not counted).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Angle (rad) or displacement (m) of a node.
    pub fn angle(&self, node: NodeId) -> f64 {
        self.full_value(node.0, &self.q, true)
    }

    /// Speed (rad/s) or velocity (m/s) of a node.
    pub fn speed(&self, node: NodeId) -> f64 {
        self.full_value(node.0, &self.v, false)
    }

    /// Speeds of the nodes `dofs` into `out`: [`Simulator::speed`] of each, the same numbers,
    /// from one product with the basis for all of them (each speed alone is a chain of
    /// dependent additions over the modes).
    pub fn speeds(&mut self, dofs: &[NodeId], out: &mut [f64]) {
        self.arch.dispatch(Speeds {
            simulator: self,
            dofs,
            out,
        })
    }

    /// [`Simulator::speeds`], inlined into [`Speeds::with_simd`].
    #[inline(always)]
    fn speeds_in_place(&mut self, dofs: &[NodeId], out: &mut [f64]) {
        let mut velocities = std::mem::take(&mut self.ws.xd);
        self.to_full(&self.v, &mut velocities, false);
        for (o, &dof) in out.iter_mut().zip(dofs) {
            *o = self.assembly.transform[dof.0]
                .iter()
                .map(|&(r, t)| t * velocities[r])
                .sum();
        }
        self.ws.xd = velocities;
    }

    /// Torque of a model element, N·m (force, N, for translational springs and tyres); NaN for
    /// a rigid element. A shaft reports the torque of its first segment (at its first node).
    #[track_caller]
    pub fn element_output(&self, element: ElementId) -> f64 {
        assert!(
            element.0 < self.assembly.element_names.len(),
            "{element:?} is not an element of this simulator's assembly"
        );
        match self.assembly.coupling(element) {
            Some(first) => {
                let c = &self.assembly.couplings[first.0];
                let (d, dd) = self.measure(first);
                laws::force_in(&c.law, self.configuration().states[first.0], d, dd) * c.output_scale
            }
            None => f64::NAN,
        }
    }

    /// Measure and its rate of a coupling (pseudo-modal: with the static response of the
    /// dropped modes to the current torque and smooth forces).
    pub fn measure(&self, coupling: CouplingId) -> (f64, f64) {
        self.coupling_measure(coupling.0)
    }

    /// [`Simulator::measure`] of coupling number `coupling`.
    pub(crate) fn coupling_measure(&self, coupling: usize) -> (f64, f64) {
        let b = &self.bases[self.current];
        let col = &b.measure[coupling * b.dim..(coupling + 1) * b.dim];
        (
            self.measure_at(b, coupling, &self.q, &self.g),
            dot(col, &self.v[..b.dim]),
        )
    }

    #[inline]
    fn measure_at(&self, b: &Basis, coupling: usize, q: &[f64], g: &[f64]) -> f64 {
        let col = &b.measure[coupling * b.dim..(coupling + 1) * b.dim];
        let p = g.len();
        let np = self.port_loads.len();
        dot(col, &q[..b.dim]) + b.measure_static[coupling] + b.resid_input[coupling] * self.torque
            - dot(&b.resid_nl[coupling * p..(coupling + 1) * p], g)
            + dot(
                &b.resid_ports[coupling * np..(coupling + 1) * np],
                &self.port_loads,
            )
    }

    /// The assembly.
    pub fn assembly(&self) -> &Assembly {
        &self.assembly
    }

    /// The options.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// The current configuration.
    pub fn configuration(&self) -> &Configuration {
        &self.bases[self.current].config
    }

    /// Number of configuration switches since `initialize`.
    pub fn switches(&self) -> u64 {
        self.switches
    }

    /// How many trial steps (the internal steps, and the rest of a step after a switch) had
    /// the measures of the switching couplings evaluated at their end since the simulator was
    /// made; at the others the crossing guard showed that no coupling could have left its
    /// state.
    pub fn measured_ends(&self) -> u64 {
        self.measured_ends
    }

    /// Number of bases built and cached.
    pub fn basis_count(&self) -> usize {
        self.bases.len()
    }

    /// Number of coordinates integrated in the current basis.
    pub fn basis_dim(&self) -> usize {
        self.bases[self.current].dim
    }

    /// Frequencies (Hz) of the modes of the current basis (pseudo-modal: the retained ones).
    pub fn basis_frequencies_hz(&self) -> Vec<f64> {
        self.bases[self.current]
            .omega
            .iter()
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// Warnings collected so far (step too long for the highest retained mode, ...).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The energy bookkeeping (dissipation terms only accumulate while tracking is on).
    pub fn energy(&self) -> EnergyBalance {
        let n = self.assembly.reduced_dim;
        let mut e = self.energy;
        let mut x = vec![0.0; n];
        let mut xd = vec![0.0; n];
        self.to_full(&self.q, &mut x, true);
        self.to_full(&self.v, &mut xd, false);
        (e.kinetic, e.strain) = mechanical_energy(&self.assembly, &x, &xd);
        e
    }

    /// A copy of the dynamic state, for bit-exact replay.
    pub fn snapshot(&self) -> SimulatorState {
        let mut s = SimulatorState::default();
        self.snapshot_into(&mut s);
        s
    }

    /// [`Simulator::snapshot`] into `out`, reusing its buffers (no allocation once they have
    /// grown: the FMU takes one before every communication step, to roll a failed one back).
    pub fn snapshot_into(&self, out: &mut SimulatorState) {
        let d = self.bases.get(self.current).map_or(0, |b| b.dim);
        out.reduced_dim = self.assembly.reduced_dim as u32;
        out.couplings = self.assembly.couplings.len() as u32;
        out.initialized = self.initialized;
        out.steps = self.steps;
        out.partial_time = self.partial_time;
        out.torque = self.torque;
        out.port_loads.clear();
        out.port_loads.extend_from_slice(&self.port_loads);
        out.switches = self.switches;
        out.configuration.clear();
        if self.initialized {
            out.configuration
                .extend_from_slice(&self.bases[self.current].config.states);
        }
        for (to, from) in [
            (&mut out.q, &self.q[..d]),
            (&mut out.v, &self.v[..d]),
            (&mut out.a, &self.a[..d]),
            (&mut out.g, &self.g[..]),
            (
                &mut out.predictor,
                if self.predicting {
                    &self.predictor[..]
                } else {
                    &[]
                },
            ),
        ] {
            to.clear();
            to.extend_from_slice(from);
        }
        out.energy = [
            self.energy.engine_work,
            self.energy.port_work,
            self.energy.viscous,
            self.energy.modal,
            self.energy.hysteresis,
            self.energy.drag,
            self.energy.road_load,
        ];
    }

    /// The first value of the state (coordinates, velocities, accelerations, smooth forces)
    /// that is not finite, if any: an input far out of range can overflow the state without
    /// a failed iteration.
    pub fn non_finite_state(&self) -> Option<f64> {
        let d = self.bases.get(self.current).map_or(0, |b| b.dim);
        let parts = [&self.q[..d], &self.v[..d], &self.a[..d], &self.g[..]];
        if parts.iter().all(|x| all_finite(x)) {
            return None;
        }
        parts
            .iter()
            .flat_map(|x| x.iter())
            .copied()
            .find(|x| !x.is_finite())
    }

    /// Restores a snapshot of this simulator (same model and options).
    pub fn restore(&mut self, s: &SimulatorState) -> Result<(), TransientError> {
        if s.reduced_dim as usize != self.assembly.reduced_dim
            || s.couplings as usize != self.assembly.couplings.len()
            || s.g.len() != self.sources.len()
            || s.port_loads.len() != self.port_loads.len()
        {
            return Err(TransientError::State(
                "the state belongs to a different model".into(),
            ));
        }
        if !s.initialized {
            self.initialized = false;
            return Ok(());
        }
        let cfg = Configuration {
            states: s.configuration.clone(),
        };
        if cfg.states.len() != self.assembly.couplings.len()
            || cfg
                .states
                .iter()
                .zip(&self.assembly.couplings)
                .any(|(st, c)| !state_fits(&c.law, *st))
        {
            return Err(TransientError::State(
                "the configuration does not fit the model".into(),
            ));
        }
        self.enter(&cfg)?;
        let d = self.bases[self.current].dim;
        if s.q.len() != d || s.v.len() != d || s.a.len() != d {
            return Err(TransientError::State(
                "the basis dimension differs (other solver options)".into(),
            ));
        }
        let p = self.sources.len();
        let stored = s.predictor.len();
        if !(stored == 0 || stored == measures::PREDICTOR * p) {
            return Err(TransientError::State(
                "the Newton predictor does not fit the model".into(),
            ));
        }
        self.predicting = stored > 0;
        if self.predicting {
            self.predictor.copy_from_slice(&s.predictor);
        }
        self.q[..d].copy_from_slice(&s.q);
        self.v[..d].copy_from_slice(&s.v);
        self.a[..d].copy_from_slice(&s.a);
        self.g.copy_from_slice(&s.g);
        self.steps = s.steps;
        self.partial_time = s.partial_time;
        self.torque = s.torque;
        self.port_loads.copy_from_slice(&s.port_loads);
        self.switches = s.switches;
        let [w, pw, vi, mo, hy, dr, ro] = s.energy;
        self.energy = EnergyBalance {
            engine_work: w,
            port_work: pw,
            viscous: vi,
            modal: mo,
            hysteresis: hy,
            drag: dr,
            road_load: ro,
            ..EnergyBalance::default()
        };
        self.initialized = true;
        Ok(())
    }

    // ---- internals ------------------------------------------------------------------------

    fn warn(&mut self, message: String) {
        if !self.warnings.contains(&message) {
            self.warnings.push(message);
        }
    }

    /// Makes `cfg` the current configuration, building its basis on first use.
    fn enter(&mut self, cfg: &Configuration) -> Result<(), TransientError> {
        self.guard.valid = false;
        self.current = match self.lookup.get(cfg) {
            Some(&i) => i,
            None => self.build(cfg)?,
        };
        Ok(())
    }

    fn build(&mut self, cfg: &Configuration) -> Result<usize, TransientError> {
        let retained = match (self.options.modes, self.options.max_frequency_hz) {
            (Some(n), Some(f)) => Retained::Both(n, f),
            (None, Some(f)) => Retained::UpTo(f),
            (Some(n), None) => Retained::Count(n),
            (None, None) => Retained::Count(usize::MAX),
        };
        let ratios = self.mode_damping.clone();
        let default = self.options.modal_damping;
        let damping = move |k: usize| ratios.get(k).copied().unwrap_or(default);
        let b = basis::build(
            &self.assembly,
            cfg,
            self.options.solver,
            retained,
            &damping,
            &self.sources,
            self.options.step,
            &mut self.ws.scratch,
            self.arch,
        )?;
        let dt = self.options.step;
        // (A held clutch's spring adds a mode above the others, there only to hold it.)
        let holds = cfg.states.contains(&HELD);
        if !holds && b.highest_hz > default_max_frequency_hz(dt) {
            let what = match b.coordinates {
                Coordinates::Modal { .. } => "retained",
                Coordinates::Physical { .. } => "model's",
            };
            let worst = self
                .bases
                .iter()
                .map(|x| x.highest_hz)
                .fold(b.highest_hz, f64::max);
            self.warnings.retain(|w| !w.starts_with("step "));
            self.warn(format!(
                "step {dt} s is longer than a tenth of the period of the highest {what} mode \
                 ({worst:.1} Hz, T/10 = {:.3e} s): that mode's period is elongated by the \
                 Newmark scheme",
                0.1 / worst
            ));
        }
        let mut b = b;
        b.pack_switching(&self.switching);
        self.bases.push(b);
        let i = self.bases.len() - 1;
        self.lookup.insert(cfg.clone(), i);
        Ok(i)
    }

    /// Full reduced coordinates from the basis coordinates (`with_static`: add `x_s`).
    #[inline(always)]
    fn to_full(&self, coords: &[f64], out: &mut [f64], with_static: bool) {
        let b = &self.bases[self.current];
        let n = self.assembly.reduced_dim;
        match &b.coordinates {
            Coordinates::Physical { .. } => out[..n].copy_from_slice(&coords[..n]),
            Coordinates::Modal { phi, x_static, .. } => {
                matvec(phi, n, b.dim, coords, out);
                if with_static {
                    for (o, s) in out[..n].iter_mut().zip(x_static) {
                        *o += s;
                    }
                }
            }
        }
    }

    #[inline]
    fn full_value(&self, dof: usize, coords: &[f64], with_static: bool) -> f64 {
        let b = &self.bases[self.current];
        let row = &self.assembly.transform[dof];
        let n = self.assembly.reduced_dim;
        row.iter()
            .map(|&(r, t)| {
                let value = match &b.coordinates {
                    Coordinates::Physical { .. } => coords[r],
                    Coordinates::Modal { phi, x_static, .. } => {
                        let mut s = if with_static { x_static[r] } else { 0.0 };
                        for k in 0..b.dim {
                            s += phi[r + k * n] * coords[k];
                        }
                        s
                    }
                };
                t * value
            })
            .sum()
    }

    /// Sets the state from full reduced coordinates in the current basis.
    fn set_full_state(&mut self, x: &[f64], xd: &[f64]) {
        let b = &self.bases[self.current];
        let n = self.assembly.reduced_dim;
        match &b.coordinates {
            Coordinates::Physical { .. } => {
                self.q[..n].copy_from_slice(&x[..n]);
                self.v[..n].copy_from_slice(&xd[..n]);
            }
            Coordinates::Modal { mphi, x_static, .. } => {
                for (t, (xi, s)) in self.ws.t.iter_mut().zip(x.iter().zip(x_static)) {
                    *t = xi - s;
                }
                matvec_t(mphi, n, b.dim, &self.ws.t, &mut self.q);
                matvec_t(mphi, n, b.dim, xd, &mut self.v);
            }
        }
    }

    /// A truncated basis drops the higher modes' share of a deflected state `x`, and with it a
    /// little of the input node's angle, the crank-angle reference: a rigid-body rotation (of
    /// the rigid mode that moves the input node most) restores it exactly without changing a
    /// deflection. Pseudo-modal coordinates only: the full solver's are exact.
    fn keep_input_angle(&mut self, x: &[f64]) {
        let b = &self.bases[self.current];
        let Coordinates::Modal { phi, .. } = &b.coordinates else {
            return;
        };
        let input = self.assembly.input;
        let n = self.assembly.reduced_dim;
        let exact: f64 = self.assembly.transform[input]
            .iter()
            .map(|&(r, t)| t * x[r])
            .sum();
        let error = exact - self.full_value(input, &self.q, true);
        let at_input = |k: usize| -> f64 {
            self.assembly.transform[input]
                .iter()
                .map(|&(r, t)| t * phi[r + k * n])
                .sum()
        };
        let Some((k, share)) = (0..b.rigid)
            .map(|k| (k, at_input(k)))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        else {
            return;
        };
        if share != 0.0 {
            self.q[k] += error / share;
        }
    }

    /// Smooth forces at the current velocities, into `self.g`.
    fn smooth_forces(&mut self) {
        let b = &self.bases[self.current];
        let d = b.dim;
        for (j, law) in b.smooth.iter().enumerate() {
            let w = dot(&b.nl[j * d..(j + 1) * d], &self.v[..d]);
            self.g[j] = law.eval(w).0;
        }
    }

    /// Acceleration from the equation of motion at the current state and held torque.
    fn recompute_acceleration(&mut self) {
        self.smooth_forces();
        let b = &self.bases[self.current];
        let d = b.dim;
        let r = &mut self.ws.r;
        for i in 0..d {
            r[i] = b.load[i] + b.input[i] * self.torque;
        }
        for (column, &load) in b.ports.chunks_exact(d).zip(&self.port_loads) {
            for i in 0..d {
                r[i] += column[i] * load;
            }
        }
        matvec(&b.damping, d, d, &self.v, &mut self.ws.y);
        for i in 0..d {
            r[i] -= self.ws.y[i];
        }
        match &b.coordinates {
            Coordinates::Modal { .. } => {
                for i in 0..d {
                    r[i] -= b.stiffness[i] * self.q[i];
                }
            }
            Coordinates::Physical { .. } => {
                matvec(&b.stiffness, d, d, &self.q, &mut self.ws.y);
                for i in 0..d {
                    r[i] -= self.ws.y[i];
                }
            }
        }
        for (j, &g) in self.g.iter().enumerate() {
            let col = &b.nl[j * d..(j + 1) * d];
            for i in 0..d {
                r[i] -= col[i] * g;
            }
        }
        match &b.coordinates {
            Coordinates::Physical { mass_inv, .. } => matvec(mass_inv, d, d, r, &mut self.a),
            Coordinates::Modal { .. } => self.a[..d].copy_from_slice(&r[..d]),
        }
    }
}

fn state_fits(law: &LawSpec, state: State) -> bool {
    match (law, state) {
        (LawSpec::Backlash { .. }, State::Mesh(_)) => true,
        (LawSpec::Clutch(c), State::Clutch(s)) => match s.side {
            laws::ClutchSide::Drive => s.stage < c.drive.len(),
            laws::ClutchSide::Coast => s.stage < c.coast.len(),
            laws::ClutchSide::Held => s.stage == 0,
        },
        (LawSpec::Linear { .. } | LawSpec::Drag { .. }, State::Fixed) => true,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::{Simulator, SolverOptions, TransientError};
    use crate::model::Model;

    /// The rattling load of these tests, N·m at time `t`: 60 N·m with a 5 Hz swing of ±20 N·m
    /// (close to the surging resonance: the loose gears rattle).
    fn rattling_torque(t: f64) -> f64 {
        60.0 + 20.0 * (2.0 * std::f64::consts::PI * 5.0 * t).sin()
    }

    /// Initializes `s` at 2000 rpm and runs the first 0.3 s of the rattling load.
    fn rattle_for_0_3_s(s: &mut Simulator) {
        s.initialize(2000.0, rattling_torque(0.0)).unwrap();
        for k in 0..3000 {
            s.step(rattling_torque(k as f64 * 1e-4)).unwrap();
        }
    }

    /// Shortened steps are Newmark steps of their own length: halves of the internal step
    /// taken by `step_by` give the run of a simulator whose internal step is the half, into
    /// the rattling of the gears (crossings and switches inside the halves); time counts them.
    /// The two operators are computed differently (factored for a shortened step), so the
    /// runs agree to rounding: 1e-13 relative until the gears rattle, then the impacts amplify
    /// it (measured: 1.3e-12 at 0.22 s after 19 switches, 1.4e-9 at 0.25 s, 2e-6 at 0.28 s).
    #[test]
    fn a_step_past_its_switch_bound_fails_naming_the_element_and_the_time() {
        // The rattle of 0.3 s takes steps of several switches; with the bound lowered to 2 the
        // first of them fails instead of being accepted half done.
        let mut s = Simulator::new(&Model::default_model(), SolverOptions::default()).unwrap();
        s.max_switches = 2;
        s.initialize(2000.0, rattling_torque(0.0)).unwrap();
        let error = (0..3000)
            .find_map(|k| s.step(rattling_torque(k as f64 * 1e-4)).err())
            .expect("a step of more than two switches");
        let TransientError::Chatter {
            element,
            switches,
            time,
        } = &error
        else {
            panic!("{error}");
        };
        assert_eq!(*switches, 2);
        assert!(s.assembly().element_names.contains(element), "{element}");
        assert_eq!(*time, s.time());
        let message = error.to_string();
        assert!(
            message.starts_with(&format!(
                "element '{element}' changed its state 2 times within one internal step at t = {time} s"
            )),
            "{message}"
        );
    }

    #[test]
    fn halved_steps_equal_the_run_of_the_half_step() {
        let model = Model::default_model();
        let half = SolverOptions {
            step: 0.5e-4,
            ..SolverOptions::default()
        };
        let mut reference = Simulator::new(&model, half).unwrap();
        let mut halved = Simulator::new(&model, SolverOptions::default()).unwrap();
        reference.initialize(2000.0, rattling_torque(0.0)).unwrap();
        halved.initialize(2000.0, rattling_torque(0.0)).unwrap();
        for k in 0..4400 {
            let torque = rattling_torque(k as f64 * 0.5e-4);
            reference.step(torque).unwrap();
            halved.step_by(torque, 0.5e-4).unwrap();
        }
        assert!(reference.switches() > 10, "the gears begin to rattle");
        assert_eq!(reference.switches(), halved.switches());
        assert_eq!(halved.steps(), 0);
        assert!((halved.time() - 0.22).abs() < 1e-12, "{}", halved.time());
        let mut worst: f64 = 0.0;
        for dof in reference.assembly().nodes() {
            let (a, b) = (reference.speed(dof), halved.speed(dof));
            worst = worst.max((a - b).abs() / a.abs().max(1.0));
        }
        assert!(worst < 1e-10, "speeds differ by {worst:e} relative");
        // The partial time survives a snapshot and its bytes.
        let bytes = halved.snapshot().to_bytes();
        let mut restored = Simulator::new(&model, SolverOptions::default()).unwrap();
        restored
            .restore(&super::SimulatorState::from_bytes(&bytes).unwrap())
            .unwrap();
        assert_eq!(restored.time().to_bits(), halved.time().to_bits());
    }

    #[test]
    fn a_step_length_outside_the_internal_step_is_refused() {
        let model = Model::default_model();
        let mut s = Simulator::new(&model, SolverOptions::default()).unwrap();
        s.initialize(2000.0, 60.0).unwrap();
        for length in [0.0, -1e-5, 1.5e-4, f64::NAN] {
            let e = s.step_by(60.0, length).unwrap_err().to_string();
            assert!(
                e.contains("must be positive and at most the internal step 0.0001 s"),
                "{length}: {e}"
            );
        }
        assert_eq!(s.time(), 0.0);
    }

    /// The step dispatched to the processor's widest instruction set gives the numbers of the
    /// baseline (SSE2) build, bit for bit: rattling gear meshes (crossings, new bases, each
    /// factorization of an operator dispatched with the step) and the smooth forces of the
    /// default model, 0.3 s.
    #[test]
    fn dispatched_step_equals_the_baseline_bit_for_bit() {
        let model = Model::default_model();
        let run = |arch: pulp::Arch| {
            let mut s = Simulator::new(&model, SolverOptions::default()).unwrap();
            s.arch = arch;
            rattle_for_0_3_s(&mut s);
            assert!(s.switches() > 50, "the load makes the gears rattle");
            (s.snapshot(), s.switches())
        };
        let (baseline, switches) = run(pulp::Arch::Scalar);
        let (dispatched, dispatched_switches) = run(pulp::Arch::new());
        assert_eq!(switches, dispatched_switches);
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&baseline.q), bits(&dispatched.q));
        assert_eq!(bits(&baseline.v), bits(&dispatched.v));
        assert_eq!(bits(&baseline.g), bits(&dispatched.g));
    }

    /// The speeds read together (one product with the basis, dispatched) are those read one
    /// by one, bit for bit, for both solvers, in the middle of a rattling load (a basis other
    /// than the first).
    #[test]
    fn speeds_read_together_equal_each_speed() {
        let model = Model::default_model();
        for solver in [super::SolverKind::PseudoModal, super::SolverKind::Full] {
            let options = SolverOptions {
                solver,
                ..SolverOptions::default()
            };
            let mut s = Simulator::new(&model, options).unwrap();
            rattle_for_0_3_s(&mut s);
            assert!(s.switches() > 10, "the load makes the gears rattle");
            let dofs: Vec<super::NodeId> = s.assembly().nodes().collect();
            let mut together = vec![0.0; dofs.len()];
            s.speeds(&dofs, &mut together);
            for (&dof, v) in dofs.iter().zip(&together) {
                assert_eq!(v.to_bits(), s.speed(dof).to_bits(), "{solver:?} {dof:?}");
            }
            assert!(together.iter().any(|v| v.abs() > 100.0), "the engine turns");
        }
    }

    /// The crossing guard changes no number: the main job's tip-in (a surge and its decay,
    /// 112 crossings) and a rattling load, each 1.5 s, with and without the guard, end in the
    /// same state bit for bit; and the guard clears most steps of the decaying surge and of
    /// steady drive (it is not idle).
    #[test]
    fn the_crossing_guard_changes_no_number() {
        let model = Model::default_model();
        let tip_in = |t: f64| 6.2 + (80.0 - 6.2) * ((t - 0.2) / 0.1).clamp(0.0, 1.0);
        // 20 modes: the default basis crosses only 36 times in the tip-in's 1.5 s.
        let twenty = SolverOptions::default().retaining(Some(20), None);
        let run = |torque: &dyn Fn(f64) -> f64, guarded: bool| {
            let mut s = Simulator::new(&model, twenty.clone()).unwrap();
            s.initialize(2000.0, torque(0.0)).unwrap();
            if !guarded {
                // No reference is ever made, so the guard clears nothing.
                s.guard.wait = u32::MAX;
            }
            for k in 0..15_000 {
                s.step(torque(k as f64 * 1e-4)).unwrap();
            }
            let measured = s.measured_ends();
            (s.snapshot().to_bytes(), s.switches(), measured)
        };
        for (name, torque) in [
            ("tip-in", &tip_in as &dyn Fn(f64) -> f64),
            ("rattle", &rattling_torque),
        ] {
            let (guarded, switches, measured) = run(torque, true);
            let (plain, plain_switches, plain_measured) = run(torque, false);
            assert_eq!(switches, plain_switches, "{name}: switches");
            assert!(guarded == plain, "{name}: the states differ");
            assert!(
                plain_measured >= 15_000,
                "{name}: every step measured without the guard"
            );
            assert!(switches > 50, "{name}: {switches} crossings");
            if name == "tip-in" {
                // 1.5 s: the ramp's crossings, then the surge decaying in one configuration.
                assert!(
                    measured < 15_000 / 4,
                    "{name}: {measured} of 15000 steps measured"
                );
            }
        }
        // Steady drive: almost no step needs its measures evaluated.
        let mut s = Simulator::new(&model, SolverOptions::default()).unwrap();
        s.initialize(2000.0, 60.0).unwrap();
        for _ in 0..10_000 {
            s.step(60.0).unwrap();
        }
        let before = s.measured_ends();
        for _ in 0..10_000 {
            s.step(60.0).unwrap();
        }
        let measured = s.measured_ends() - before;
        assert!(
            measured < 100,
            "steady drive: {measured} of 10000 steps measured"
        );
    }

    /// The operators of a step, factored (a partial step's: `L` and `L^-1 B`) and explicit (the
    /// nominal step's: `[S^-1; B^T S^-1]`), against the dense inverse of `S = I + h/2 C + h^2/4
    /// K`: `E = h/2 B^T S^-1 B` and its column maxima, and the linear part and end velocity of a
    /// step from a given right-hand side; each filled by the baseline code and by the code of
    /// this processor's widest instruction set.
    #[test]
    fn the_partial_step_operator_matches_the_dense_inverse() {
        let model = Model::default_model();
        let mut s = Simulator::new(&model, SolverOptions::default()).unwrap();
        s.initialize(2000.0, 60.0).unwrap();
        let b = &s.bases[s.current];
        let (d, p) = (b.dim, b.smooth.len());
        let archs = [pulp::Arch::Scalar, pulp::Arch::new()];
        for (explicit, arch) in [false, true]
            .into_iter()
            .flat_map(|e| archs.map(|a| (e, a)))
        {
            let h = 0.37e-4;
            let mut op = super::Operator::with_capacity(d, p);
            op.fill(arch, b, h, explicit, &mut vec![0.0; d * d])
                .unwrap();
            let mut sm = vec![0.0; d * d];
            for j in 0..d {
                for i in 0..d {
                    sm[i + j * d] = 0.5 * h * b.damping[i + j * d];
                }
                sm[j + j * d] += 1.0 + 0.25 * h * h * b.stiffness[j];
            }
            let mut inv = vec![0.0; d * d];
            super::dense::spd_inverse(&mut sm.clone(), d, &mut inv, &mut vec![0.0; d * d]).unwrap();
            let mut sb = vec![0.0; d * p];
            for k in 0..p {
                super::dense::matvec(
                    &inv,
                    d,
                    d,
                    &b.nl[k * d..(k + 1) * d],
                    &mut sb[k * d..(k + 1) * d],
                );
            }
            for k in 0..p {
                for l in 0..p {
                    let exact = 0.5
                        * h
                        * super::dense::dot(&b.nl[k * d..(k + 1) * d], &sb[l * d..(l + 1) * d]);
                    let got = op.e[k + l * p];
                    assert!(got.abs() <= op.e_column_max[l], "column maximum of E");
                    assert!(
                        (got - exact).abs() <= 1e-12 * exact.abs().max(1e-300) + 1e-18,
                        "E[{k},{l}] {got} vs {exact}"
                    );
                }
            }
            let r: Vec<f64> = (0..d).map(|i| (i as f64 * 0.3).cos()).collect();
            let mut out = vec![0.0; super::basis::padded_rows(d + p)];
            op.linear(d, p, &r, &mut out);
            let mut exact = vec![0.0; d];
            super::dense::matvec(&inv, d, d, &r, &mut exact);
            for k in 0..p {
                let m = super::dense::dot(&b.nl[k * d..(k + 1) * d], &exact);
                assert!(
                    (out[d + k] - m).abs() <= 1e-12 * (1.0 + m.abs()),
                    "measure {k}"
                );
            }
            let g: Vec<f64> = (0..p).map(|k| 1.0 + k as f64).collect();
            op.finish(d, &g, &mut out);
            for i in 0..d {
                let v = exact[i] - (0..p).map(|k| 0.5 * h * g[k] * sb[i + k * d]).sum::<f64>();
                assert!(
                    (out[i] - v).abs() <= 1e-12 * (1.0 + v.abs()),
                    "velocity {i}: {} vs {v}",
                    out[i]
                );
            }
        }
    }

    /// A predictor of another length than the model's is rejected by name.
    #[test]
    fn a_predictor_of_another_length_is_rejected() {
        let model = Model::default_model();
        let mut s = Simulator::new(&model, SolverOptions::default()).unwrap();
        s.initialize(2000.0, 60.0).unwrap();
        s.step(60.0).unwrap();
        let mut state = s.snapshot();
        state.predictor.pop();
        let mut other = Simulator::new(&model, SolverOptions::default()).unwrap();
        let message = other.restore(&state).unwrap_err().to_string();
        assert!(
            message.contains("the Newton predictor does not fit the model"),
            "{message}"
        );
    }

    /// The energy a switch's projection leaves out, by [`super::projection_loss`], against the
    /// difference of the two states' totals, for every neighbouring configuration of a driving
    /// state (its sign is not fixed here: the state is not in the neighbour's linear pieces).
    /// At 20 rpm the totals are small and the two agree to 1e-9; at 2000 rpm the vehicle's
    /// kinetic energy (some 4e4 J) leaves the totals' difference only its rounding, to which the
    /// two still agree.
    #[test]
    fn projection_loss_is_the_difference_of_the_totals() {
        let model = Model::default_model();
        for (rpm, torque) in [(20.0, 5.0), (2000.0, 60.0)] {
            let mut s = Simulator::new(&model, SolverOptions::default()).unwrap();
            s.initialize(rpm, torque).unwrap();
            for _ in 0..200 {
                s.step(torque).unwrap();
            }
            let n = s.assembly.reduced_dim;
            let (mut x, mut xd) = (vec![0.0; n], vec![0.0; n]);
            s.to_full(&s.q, &mut x, true);
            s.to_full(&s.v, &mut xd, false);
            let (k0, s0) = super::mechanical_energy(&s.assembly, &x, &xd);
            // Each total sums some 30 terms of up to its own size, twice: 64 ulps of it.
            let rounding = 64.0 * f64::EPSILON * (k0 + s0);
            let mut checked = 0;
            for ci in s.switching.clone() {
                let c = s.assembly.couplings[ci].clone();
                let start = s.bases[s.current].config.clone();
                for upward in [false, true] {
                    let mut key = start.clone();
                    key.states[ci] = crate::laws::neighbour(start.states[ci], upward);
                    if key == start || !super::state_fits(&c.law, key.states[ci]) {
                        continue;
                    }
                    s.enter(&key).unwrap();
                    s.set_full_state(&x, &xd);
                    let (mut x1, mut xd1) = (vec![0.0; n], vec![0.0; n]);
                    s.to_full(&s.q, &mut x1, true);
                    s.to_full(&s.v, &mut xd1, false);
                    let (k1, s1) = super::mechanical_energy(&s.assembly, &x1, &xd1);
                    let loss =
                        super::switching::projection_loss(&s.assembly, (&x, &xd), (&x1, &xd1));
                    let totals = (k0 + s0) - (k1 + s1);
                    assert!(
                        (loss - totals).abs() <= 1e-9 * loss.abs() + rounding,
                        "{rpm} rpm, coupling {ci}: loss {loss} vs totals {totals} (of {})",
                        k0 + s0
                    );
                    s.enter(&start).unwrap();
                    s.set_full_state(&x, &xd);
                    checked += 1;
                }
            }
            assert!(checked >= 5, "{checked} neighbouring configurations");
        }
    }

    #[test]
    fn hermite_crossing_of_a_cubic_is_exact() {
        // f(s) = s^3 - 0.125: root 0.5; f(0) = -0.125, f'(0) = 0, f(1) = 0.875, f'(1) = 3.
        let s = super::step::crossing(-0.125, 0.0, 0.875, 3.0);
        assert!((s - 0.5).abs() < 1e-15);
        // Linear: root at 0.25.
        assert!((super::step::crossing(-1.0, 4.0, 3.0, 4.0) - 0.25).abs() < 1e-15);
        // (s - 3/16)(s - 1/2)(s - 13/16) = s^3 - 1.5 s^2 + 0.65234375 s - 0.076171875 (all
        // exact), with either side inside: the first of its three roots.
        for sign in [1.0, -1.0] {
            let (f, r) = (0.076171875 * sign, 0.65234375 * sign);
            let s = super::step::crossing(-f, r, f, r);
            assert!((s - 0.1875).abs() < 1e-15, "{s}");
        }
    }

    #[test]
    fn energy_limited_step_stays_within_the_room() {
        // A correction that lowers the energy is applied in full.
        assert_eq!(super::switching::energy_limited_step(-3.0, 1.0, 0.0), 1.0);
        // 2 l + 2 l^2 <= 1.5: l = 0.5 exactly.
        assert!((super::switching::energy_limited_step(2.0, 2.0, 1.5) - 0.5).abs() < 1e-15);
        // -1 l + 4 l^2 <= 0: l = 0.25 (the energy first falls, then rises back).
        assert!((super::switching::energy_limited_step(-1.0, 4.0, 0.0) - 0.25).abs() < 1e-15);
        // No room and rising energy: nothing applied.
        assert_eq!(super::switching::energy_limited_step(1.0, 1.0, 0.0), 0.0);
    }
}
