//! The per-point table: ρ, predicted η, engine η and engine slip speed at each marked point,
//! in Markdown, for the recording's text view and for `report.md`.

use std::fmt::Write;

use crate::compare::FeatureRow;
use crate::trajectory::PathFeatureKind;

/// The kinds the per-point story is about: inflexions, knots and curvature extrema.
pub(crate) const STORY_KINDS: &[PathFeatureKind] = &[
    PathFeatureKind::Inflexion,
    PathFeatureKind::Knot,
    PathFeatureKind::CurvatureExtremum,
];

fn kind_name(kind: PathFeatureKind) -> &'static str {
    match kind {
        PathFeatureKind::Waypoint => "waypoint",
        PathFeatureKind::Knot => "knot",
        PathFeatureKind::Inflexion => "inflexion",
        PathFeatureKind::CurvatureExtremum => "curvature extremum",
    }
}

/// The Markdown table of the rows of `rows` whose kind is in `kinds`, in path order; `None`
/// when no row is of those kinds.
pub(crate) fn points_table(rows: &[FeatureRow], kinds: &[PathFeatureKind]) -> Option<String> {
    let picked: Vec<&FeatureRow> = rows
        .iter()
        .filter(|r| kinds.contains(&r.feature.kind))
        .collect();
    if picked.is_empty() {
        return None;
    }
    let mut o = String::from(
        "| point | kind | t (s) | s (m) | ρ (m) | predicted η | engine η | engine slip speed (m/s) | τ2 − τ1 (N m) |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for r in picked {
        let f = &r.feature;
        let rho = f
            .radius_m
            .map_or("straight".to_string(), |v| format!("{v:.3}"));
        let _ = writeln!(
            o,
            "| {} | {} | {:.3} | {:.3} | {rho} | {:.4} | {:.4} | {:.5} | {:.5} |",
            f.label,
            kind_name(f.kind),
            f.t_s,
            f.s_m,
            r.predicted_eta,
            r.engine_eta,
            r.engine_slip_speed_mps,
            r.torque_difference_nm
        );
    }
    Some(o)
}
