//! Subcommands of the `driveline` binary.

pub mod ias;
pub mod orders;
pub mod probe;
mod table;
