//! Wheel–ground friction: the law both sides consult ([`FrictionLaw`], in `law.rs`) and the
//! identification of its coefficient from load-cell pulls (the paper's Eq. 7, here).
//!
//! For each load case the robot (mass `m`) carrying a load `m_L` is pulled until it slides; the
//! pull force in kgf over the total mass in kg is the friction coefficient (g cancels). The
//! identified coefficient is the mean over the cases; the spread within and between cases is
//! kept as the uncertainty.

mod law;

pub use law::FrictionLaw;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, read_text};
use crate::units::{fmt_num, within};

/// Largest friction coefficient a pull may give, and the top of the scenario's μ range
/// (`scenario::bounds::MU_RANGE`).
pub(crate) const MAX_MU: f64 = 2.0;

/// μ_c the paper identified from its Table 1 (Eq. 7), for a bare URDF that no scenario gives a
/// μ for.
pub const PAPER_MU_C: f64 = 0.355;

/// Largest robot or load mass, kg.
pub(crate) const MAX_MASS_KG: f64 = 1.0e4;

/// A load-cell data file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadCellData {
    /// Mass of the robot being pulled, kg, in [0.01, 1e4].
    pub robot_mass_kg: f64,
    /// Unit of the pulls: `"kgf"` or `"N"`.
    pub force_unit: ForceUnit,
    /// The load cases.
    #[serde(rename = "case")]
    pub cases: Vec<LoadCase>,
}

/// Unit of the recorded pull forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
pub enum ForceUnit {
    /// Kilogram-force: divided by a mass in kg gives μ directly.
    #[serde(rename = "kgf")]
    Kgf,
    /// Newton: divided by the weight in N.
    #[serde(rename = "N")]
    Newton,
}

impl ForceUnit {
    /// The unit as written in the file.
    pub fn symbol(self) -> &'static str {
        match self {
            ForceUnit::Kgf => "kgf",
            ForceUnit::Newton => "N",
        }
    }
}

/// One load case.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadCase {
    /// Label.
    pub name: String,
    /// Extra load on the robot, kg, in [0, 1e4].
    pub load_mass_kg: f64,
    /// The recorded pull forces, in [`LoadCellData::force_unit`]: positive, and each giving a
    /// friction coefficient of at most [`MAX_MU`].
    pub pulls: Vec<f64>,
}

/// μ of one load case.
#[derive(Debug, Clone, Serialize)]
pub struct CaseFriction {
    /// Label.
    pub name: String,
    /// Extra load, kg.
    pub load_mass_kg: f64,
    /// Number of pulls.
    pub pulls: usize,
    /// Mean pull, in the file's unit.
    pub mean_force: f64,
    /// μ_i = mean force / total weight.
    pub mu: f64,
    /// Sample standard deviation of the per-pull μ.
    pub mu_std: f64,
}

/// The identified friction coefficient.
#[derive(Debug, Clone, Serialize)]
pub struct FrictionEstimate {
    /// Per-case values.
    pub cases: Vec<CaseFriction>,
    /// μ_c = mean of the per-case μ (Eq. 7).
    pub mu_c: f64,
    /// Sample standard deviation of the per-case μ (between-case spread).
    pub mu_between_case_std: f64,
    /// Smallest and largest per-case μ.
    pub mu_range: [f64; 2],
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (mean, var.sqrt())
}

impl LoadCellData {
    /// Reads and validates a load-cell TOML file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = read_text(path)?;
        let data: LoadCellData = crate::config::parse_toml(path, &text)?;
        data.validate(path)?;
        Ok(data)
    }

    fn validate(&self, path: &Path) -> Result<()> {
        within("robot_mass_kg", self.robot_mass_kg, 0.01, MAX_MASS_KG, "kg")
            .map_err(|e| e.in_file(path, ""))?;
        if self.cases.is_empty() {
            return Err(Error::invalid(
                path,
                "case",
                "at least one [[case]] is needed",
            ));
        }
        for (i, c) in self.cases.iter().enumerate() {
            within(
                &format!("case[{i}].load_mass_kg"),
                c.load_mass_kg,
                0.0,
                MAX_MASS_KG,
                "kg",
            )
            .map_err(|e| e.in_file(path, ""))?;
            if c.pulls.is_empty() {
                return Err(Error::invalid(
                    path,
                    format!("case[{i}].pulls"),
                    "no pulls recorded",
                ));
            }
            if let Some(bad) = c.pulls.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
                return Err(Error::invalid(
                    path,
                    format!("case[{i}].pulls"),
                    format!(
                        "every pull must be a positive number, got {}",
                        fmt_num(*bad)
                    ),
                ));
            }
            let weight = (self.robot_mass_kg + c.load_mass_kg) * self.g();
            if let Some(f) = c.pulls.iter().find(|f| **f / weight > MAX_MU) {
                return Err(Error::invalid(
                    path,
                    format!("case[{i}].pulls"),
                    format!(
                        "a pull of {} {} on {} kg gives mu = {}, above {MAX_MU}: check the unit and the masses",
                        fmt_num(*f),
                        self.force_unit.symbol(),
                        fmt_num(self.robot_mass_kg + c.load_mass_kg),
                        fmt_num(f / weight)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The weight of 1 kg in the file's force unit.
    fn g(&self) -> f64 {
        match self.force_unit {
            ForceUnit::Kgf => 1.0,
            ForceUnit::Newton => crate::model::GRAVITY_MPS2,
        }
    }

    /// Eq. 7: μ per case and μ_c.
    pub fn estimate(&self) -> FrictionEstimate {
        let g = self.g();
        let cases: Vec<CaseFriction> = self
            .cases
            .iter()
            .map(|c| {
                let weight = (self.robot_mass_kg + c.load_mass_kg) * g;
                let mus: Vec<f64> = c.pulls.iter().map(|f| f / weight).collect();
                let (mean_force, _) = mean_std(&c.pulls);
                let (_, mu_std) = mean_std(&mus);
                CaseFriction {
                    name: c.name.clone(),
                    load_mass_kg: c.load_mass_kg,
                    pulls: c.pulls.len(),
                    mean_force,
                    mu: mean_force / weight,
                    mu_std,
                }
            })
            .collect();
        let mus: Vec<f64> = cases.iter().map(|c| c.mu).collect();
        let (mu_c, between) = mean_std(&mus);
        let lo = mus.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = mus.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        FrictionEstimate {
            cases,
            mu_c,
            mu_between_case_std: between,
            mu_range: [lo, hi],
        }
    }
}
