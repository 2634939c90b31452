//! Driveline: torsional dynamics of vehicle drivelines.
//!
//! Layers, each depending only on the ones above it (see the README's Architecture section):
//! [`model`] (model file) -> [`assembly`] (DOFs, constraints, matrices) -> [`laws`] (constitutive
//! laws) -> [`modal`] (eigenproblem per configuration) -> [`transient`] (time integration) ->
//! [`fmi`] (co-simulation slave and the FMI 2.0 / 3.0 C ABI of the `cdylib`).

pub mod assembly;
pub mod fmi;
pub mod laws;
pub mod modal;
pub mod model;
pub mod transient;
