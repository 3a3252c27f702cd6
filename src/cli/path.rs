//! `cosim path SCENARIO [--out FILE]`: the sampled reference and its marked points as CSV.

use std::path::{Path, PathBuf};

use super::Outcome;
use crate::pipeline::analytic;
use crate::report::{check_out_file_against, write_atomic};
use crate::scenario::Scenario;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct PathCommand {
    /// A scenario `.toml`.
    scenario: PathBuf,
    /// Output CSV (default `out/<name>_path.csv`).
    #[arg(long)]
    out: Option<PathBuf>,
}

impl PathCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        run(&self.scenario, self.out.clone())
    }
}

fn run(file: &Path, out: Option<PathBuf>) -> crate::Result<Outcome> {
    let s = Scenario::load(file)?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}_path.csv", s.name)));
    let feat_path = out.with_extension("features.csv");
    // Before the computation: both outputs must be writable files.
    let inputs = s.input_files();
    check_out_file_against(&out, &inputs)?;
    check_out_file_against(&feat_path, &inputs)?;
    let a = analytic(&s)?;
    let mut text = String::from(
        "t_s,s_m,x_m,y_m,theta_rad,kappa_1pm,dkappa_ds_1pm2,v_mps,v_dot_mps2,omega_radps,omega_dot_radps2\n",
    );
    for r in &a.reference.samples {
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{}\n",
            r.t_s,
            r.s_m,
            r.x_m,
            r.y_m,
            r.theta_rad,
            r.kappa_1pm,
            r.dkappa_ds_1pm2,
            r.v_mps,
            r.v_dot_mps2,
            r.omega_radps,
            r.omega_dot_radps2
        ));
    }
    let mut feats =
        String::from("label,kind,t_s,s_m,x_m,y_m,radius_m,kappa_1pm,heading_rate_sign_change\n");
    for f in &a.features {
        feats.push_str(&format!(
            "{},{:?},{},{},{},{},{},{},{}\n",
            f.label,
            f.kind,
            f.t_s,
            f.s_m,
            f.x_m,
            f.y_m,
            f.radius_m.map_or(String::new(), |r| r.to_string()),
            f.kappa_1pm,
            f.heading_rate_sign_change
        ));
    }
    write_atomic(&out, text.as_bytes())?;
    write_atomic(&feat_path, feats.as_bytes())?;
    println!(
        "{} samples ({:.3} m, {:.3} s) -> {}; {} marked points -> {}",
        a.reference.samples.len(),
        a.reference.path.as_ref().map_or(0.0, |p| p.length_m()),
        a.reference.profile.duration_s(),
        out.display(),
        a.features.len(),
        feat_path.display()
    );
    Ok(Outcome::Ok)
}
