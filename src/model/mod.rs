//! The model file (`driveline-model/1`): data types, parsing (TOML or JSON) and validation.
//!
//! Everything is SI: kg·m², kg, N·m/rad, N/m, N·m·s/rad, N·s/m, m, rad, rad/s. This module has no
//! solver code; it turns text into a [`Model`] whose every reference has been checked, or into a
//! [`ModelError`] that names the file, the item and the field at fault.
#![forbid(unsafe_code)]

mod error;
mod types;
mod validate;

pub use error::{ModelError, toml_syntax_message};
pub use types::*;
pub use validate::{MAX_DEGREES_OF_FREEDOM, MAX_MAGNITUDE};

use std::path::Path;

/// The only format string this version reads.
pub const MODEL_FORMAT: &str = "driveline-model/1";

/// The compact front-wheel-drive car embedded in the binary as the default model.
pub const DEFAULT_MODEL_TOML: &str = include_str!("../../examples/compact_fwd_car.toml");
/// File name reported for the embedded default model.
pub const DEFAULT_MODEL_NAME: &str = "<embedded compact_fwd_car.toml>";

impl Model {
    /// Reads and validates a model file; `.json` files are read as JSON, anything else as TOML.
    pub fn from_path(path: &Path) -> Result<Model, ModelError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|cause| ModelError::Io {
            file: file.clone(),
            cause,
        })?;
        let is_json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        if is_json {
            Model::from_json_str(&text, &file)
        } else {
            Model::from_toml_str(&text, &file)
        }
    }

    /// Parses and validates TOML text; `file` names the source in error messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Model, ModelError> {
        let value: toml::Table = toml::from_str(text).map_err(|e| ModelError::Syntax {
            file: file.to_string(),
            message: toml_syntax_message(text, &e),
        })?;
        Model::from_table(value, file)
    }

    /// Parses and validates JSON text with the same structure as the TOML format.
    pub fn from_json_str(text: &str, file: &str) -> Result<Model, ModelError> {
        let value: toml::Table = serde_json::from_str(text).map_err(|e| ModelError::Syntax {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        Model::from_table(value, file)
    }

    /// The embedded default model (the compact front-wheel-drive car of `examples/`).
    pub fn default_model() -> Model {
        Model::from_toml_str(DEFAULT_MODEL_TOML, DEFAULT_MODEL_NAME)
            .expect("the embedded default model is validated by the test suite")
    }

    fn from_table(table: toml::Table, file: &str) -> Result<Model, ModelError> {
        let raw = types::RawModel::from_table(table, file)?;
        validate::validate(raw, file)
    }

    /// Re-validates after a change to the physical values (e.g. an FMU start value).
    pub fn revalidate(self) -> Result<Model, ModelError> {
        let file = self.file.clone();
        validate::validate(self.into_raw(), &file)
    }

    /// Index of the node with this name (including inner shaft nodes).
    pub fn node_index(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.name == name)
    }

    /// Index of the element with this name.
    pub fn element_index(&self, name: &str) -> Option<usize> {
        self.elements.iter().position(|e| e.name() == name)
    }
}
