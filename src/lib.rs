//! Driveline: torsional dynamics of vehicle drivelines.
//!
//! Layers, each depending only on the ones above it (see the README's Architecture section):
//! [`model`] (model file) -> [`assembly`] (DOFs, constraints, matrices) -> [`laws`] (constitutive
//! laws) -> [`modal`] (eigenproblem per configuration) -> [`frequency`] (forced response,
//! run-up, Campbell data).

pub mod assembly;
pub mod frequency;
pub mod laws;
pub mod modal;
pub mod model;
