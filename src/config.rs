//! Strict TOML input (the only user of `toml`): errors name the failing field and line.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

/// Parses TOML into `T`, naming the failing field (dotted path) and the line.
pub(crate) fn parse_toml<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T> {
    let de = toml::Deserializer::parse(text).map_err(|e| toml_error(path, text, &e, ""))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        toml_error(path, text, e.inner(), &field)
    })
}

/// An [`Error::Invalid`] from a TOML error.
fn toml_error(path: &Path, text: &str, e: &toml::de::Error, field: &str) -> Error {
    let mut message = e.message().trim().to_string();
    if let Some(span) = e.span() {
        let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
        message = format!("{message} (line {line})");
    }
    let field = if field.is_empty() || field == "." {
        "toml".to_string()
    } else {
        field.to_string()
    };
    Error::invalid(path, field, message)
}
