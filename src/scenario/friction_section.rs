//! `[friction]`: μ given or identified from load-cell data, and the engine's μ.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::bounds;
use super::input::{check_input_file, section};
use crate::error::{Error, Result};
use crate::friction::{FrictionEstimate, LoadCellData};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FrictionSection {
    /// Wheel–ground μ, in [0.01, 2] (as is one identified from `load_cell_data`).
    mu: Option<f64>,
    load_cell_data: Option<PathBuf>,
    /// The engine's μ, in [0.01, 2] (default: `mu`).
    engine_mu: Option<f64>,
}

/// `[friction]` resolved: μ on both sides, where it came from and, when identified, the
/// estimate and its data file.
pub(super) struct ResolvedFriction {
    pub(super) mu: f64,
    pub(super) mu_source: String,
    pub(super) engine_mu: f64,
    pub(super) estimate: Option<FrictionEstimate>,
    pub(super) load_cell_path: Option<PathBuf>,
}

impl FrictionSection {
    /// μ given or identified from the load-cell data (relative to `dir`), and the engine's μ,
    /// each checked to lie in the allowed range.
    pub(super) fn resolve(&self, path: &Path, dir: &Path) -> Result<ResolvedFriction> {
        let (mu, mu_source, estimate) = match (self.mu, &self.load_cell_data) {
            (Some(mu), None) => (mu, format!("given: mu = {mu}"), None),
            (None, Some(data)) => {
                let data_path = dir.join(data);
                check_input_file(&data_path)
                    .map_err(|m| Error::invalid(path, "friction.load_cell_data", m))?;
                let est = LoadCellData::load(&data_path)?.estimate();
                (
                    est.mu_c,
                    format!("identified from {} (Eq. 7)", data_path.display()),
                    Some(est),
                )
            }
            _ => {
                return Err(Error::invalid(
                    path,
                    "friction",
                    "give exactly one of `mu` or `load_cell_data`",
                ));
            }
        };
        let mu_field = if estimate.is_some() {
            "friction.load_cell_data"
        } else {
            "friction.mu"
        };
        section(path, "", bounds::mu(mu_field, mu))?;
        let engine_mu = self.engine_mu.unwrap_or(mu);
        section(path, "", bounds::mu("friction.engine_mu", engine_mu))?;
        Ok(ResolvedFriction {
            mu,
            mu_source,
            engine_mu,
            estimate,
            load_cell_path: self.load_cell_data.as_ref().map(|d| dir.join(d)),
        })
    }
}
