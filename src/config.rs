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

/// Exactly `N` numbers, for `#[serde(deserialize_with = "exact")]` on a `[f64; N]` field:
/// serde's own arrays take the first `N` of a longer list and drop the rest without a word.
pub(crate) fn exact<'de, D, const N: usize>(d: D) -> std::result::Result<[f64; N], D::Error>
where
    D: serde::Deserializer<'de>,
{
    let v = <Vec<f64> as serde::Deserialize>::deserialize(d)?;
    v.try_into().map_err(|v: Vec<f64>| {
        serde::de::Error::invalid_length(v.len(), &format!("{N} numbers").as_str())
    })
}

/// [`exact`] for an optional field (`#[serde(default, deserialize_with = "exact_opt")]`).
pub(crate) fn exact_opt<'de, D, const N: usize>(
    d: D,
) -> std::result::Result<Option<[f64; N]>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    exact(d).map(Some)
}

/// [`exact`] for every row of a list (`#[serde(deserialize_with = "exact_rows")]`).
pub(crate) fn exact_rows<'de, D, const N: usize>(
    d: D,
) -> std::result::Result<Vec<[f64; N]>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    let rows = <Vec<Vec<f64>> as serde::Deserialize>::deserialize(d)?;
    rows.into_iter()
        .enumerate()
        .map(|(k, v)| {
            let n = v.len();
            v.try_into()
                .map_err(|_| serde::de::Error::custom(format!("row {k} has {n} numbers, not {N}")))
        })
        .collect()
}
