//! Driveline: torsional dynamics of vehicle drivelines.
//!
//! Layers, each depending only on the ones above it (see docs/architecture.md):
//! [`model`] (model file) -> [`assembly`] (DOFs, constraints, matrices) -> [`laws`] (constitutive
//! laws) -> [`modal`] (eigenproblem per configuration) -> [`transient`] (time integration) and
//! [`frequency`] (forced response, run-up, Campbell data) -> [`fmi`] (co-simulation slave and
//! the FMI 2.0 / 3.0 C ABI of the `cdylib`); [`signal`] (IAS demodulation, order tracking,
//! synthetic probe) stands on slices of samples; [`engine`] (a crank-angle-resolved
//! reciprocating engine, `engine-model/1`) on its own file; [`snapshot`] is the one byte
//! format of saved states (the simulator's and the FMUs').
//!
//! The types most callers need are re-exported here, with the one [`Error`] of every layer;
//! `examples/library.rs` loads a model, prints its modes and runs a tip-in.

pub mod assembly;
pub mod engine;
mod error;
pub mod fmi;
pub mod frequency;
pub mod io;
pub mod laws;
pub mod modal;
pub mod model;
pub mod signal;
pub mod snapshot;
pub mod study;
pub mod transient;
pub mod vehicle;

pub use assembly::{Assembly, CouplingId, ElementId, NodeId};
pub use error::{Error, Result};
pub use laws::Configuration;
pub use model::Model;
pub use transient::{RunOutput, Scenario, Simulator, SimulatorState, SolverKind, SolverOptions};
