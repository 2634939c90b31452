//! Errors of reading and validating a model file; each names the file, the item and the field.

/// A model file that cannot be read or does not describe a valid driveline.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{file}: cannot read the model file: {cause}")]
    Io {
        /// Model file.
        file: String,
        /// The I/O error (in the message, not a source: a chain of causes would repeat it).
        cause: std::io::Error,
    },
    /// The text is not valid TOML/JSON, or a top-level key is wrong.
    #[error("{file}: {message}")]
    Syntax {
        /// Model file.
        file: String,
        /// Parser message.
        message: String,
    },
    /// The `format` key is missing or not `driveline-model/1`.
    #[error("{file}: field 'format': expected \"driveline-model/1\", found \"{found}\"")]
    Format {
        /// Model file.
        file: String,
        /// The format string found (empty when missing).
        found: String,
    },
    /// A node, element or load table does not match its type (unknown field, missing field,
    /// wrong value type, unknown element type).
    #[error("{file}: {item} '{name}': {message}")]
    Item {
        /// Model file.
        file: String,
        /// "node", "element" or "load".
        item: &'static str,
        /// Name of the item (or `#n`, its position, when it has no name).
        name: String,
        /// What is wrong, with the field name.
        message: String,
    },
    /// A field holds a value that is not allowed.
    #[error("{file}: {item} '{name}': field '{field}': {reason}")]
    Invalid {
        /// Model file.
        file: String,
        /// "node", "element", "load" or "model".
        item: &'static str,
        /// Name of the item.
        name: String,
        /// Field name.
        field: String,
        /// What is wrong.
        reason: String,
    },
}

/// A TOML parse error on one line: `line L, column C: message` (the parser's own text is a
/// multi-line snippet of the file).
pub fn toml_syntax_message(text: &str, error: &toml::de::Error) -> String {
    let message = error.message().trim();
    match error.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message.to_string(),
    }
}
