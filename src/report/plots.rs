//! The run's PNG plots: the path (Fig. 4), the yaw rate, the torques, η and the slip speeds,
//! drawn by the chart engine ([`super::chart`]).

use std::path::Path;

use rayon::prelude::*;

use super::chart::{BLACK, BLUE, Colour, GREEN, ORANGE, PURPLE, Series, chart};
use crate::error::Result;
use crate::model::WHEEL_NAMES;
use crate::pipeline::RunResult;
use crate::series::{Interval, MAX_DRAWN_POINTS, stride};
use crate::trajectory::PathFeatureKind;

/// The three time series of a run, aligned, with the stride that keeps a plotted series at
/// most [`MAX_DRAWN_POINTS`] points.
struct Samples<'a> {
    reference: &'a [crate::trajectory::Sample],
    model: &'a [crate::dynamics::DynSample],
    engine: &'a [crate::engine::EngineStep],
    /// How many samples all three have.
    len: usize,
    stride: usize,
}

impl<'a> Samples<'a> {
    fn of(res: &'a RunResult) -> Samples<'a> {
        let reference = &res.analytic.reference.samples;
        let model = &res.analytic.prediction.samples;
        let engine = &res.engine.steps;
        let len = engine.len().min(reference.len()).min(model.len());
        Samples {
            reference,
            model,
            engine,
            len,
            stride: stride(len, MAX_DRAWN_POINTS),
        }
    }

    /// A series of every `stride`-th sample (only those are read), finite points only.
    fn series(&self, name: &str, color: Colour, f: impl Fn(usize) -> (f64, f64)) -> Series {
        Series {
            name: name.into(),
            points: (0..self.len)
                .step_by(self.stride)
                .map(f)
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect(),
            color,
            width_px: 2,
        }
    }
}

/// One plot of a run, written into a folder.
type Plot = fn(&RunResult, &Path) -> Result<()>;

/// Writes `path.png`, `omega.png`, `torque.png`, `eta.png` and `slip.png` into `dir`, one per
/// task on all cores (the first error in that order is the one reported).
pub(super) fn write_plots(res: &RunResult, dir: &Path) -> Result<()> {
    const PLOTS: [Plot; 5] = [path_plot, omega_plot, torque_plot, eta_plot, slip_plot];
    let done: Vec<Result<()>> = PLOTS.par_iter().map(|p| p(res, dir)).collect();
    done.into_iter().collect()
}

/// The marked points of the path as short crosses, one unnamed series each, and a named empty
/// series per kind for the legend.
fn feature_crosses(res: &RunResult) -> Vec<Series> {
    let mut out = Vec::new();
    for (kind, color, name) in [
        (PathFeatureKind::Waypoint, BLACK, "waypoints B_i"),
        (PathFeatureKind::Inflexion, GREEN, "inflexions (kappa = 0)"),
        (
            PathFeatureKind::CurvatureExtremum,
            PURPLE,
            "curvature extrema",
        ),
    ] {
        let mut any = false;
        for f in res.analytic.features.iter().filter(|f| f.kind == kind) {
            let h = 0.04;
            any = true;
            out.push(Series {
                name: String::new(),
                points: vec![
                    (f.x_m - h, f.y_m),
                    (f.x_m + h, f.y_m),
                    (f.x_m, f.y_m),
                    (f.x_m, f.y_m + h),
                    (f.x_m, f.y_m - h),
                    (f.x_m, f.y_m),
                ],
                color,
                width_px: 2,
            });
        }
        if any {
            out.push(Series {
                name: name.into(),
                points: Vec::new(),
                color,
                width_px: 2,
            });
        }
    }
    out
}

/// Path (Fig. 4), with the marked points as short crosses.
fn path_plot(res: &RunResult, dir: &Path) -> Result<()> {
    let run = Samples::of(res);
    let (reference, engine) = (run.reference, run.engine);
    let mut series = vec![
        run.series("reference path", BLUE, |k| {
            (reference[k].x_m, reference[k].y_m)
        })
        .thick(),
        run.series("engine track", ORANGE, |k| {
            (engine[k].position_m[0], engine[k].position_m[1])
        }),
    ];
    series.extend(feature_crosses(res));
    chart(
        &dir.join("path.png"),
        "path: reference and engine (cf. paper Fig. 4)",
        "x (m)",
        "y (m)",
        series,
        &[],
        true,
    )
}

fn omega_plot(res: &RunResult, dir: &Path) -> Result<()> {
    let run = Samples::of(res);
    let (reference, engine) = (run.reference, run.engine);
    chart(
        &dir.join("omega.png"),
        "yaw rate and yaw acceleration (cf. paper Fig. 6)",
        "t (s)",
        "rad/s, rad/s^2",
        vec![
            run.series("Omega reference", BLUE, |k| {
                (reference[k].t_s, reference[k].omega_radps)
            })
            .thick(),
            run.series("Omega engine", ORANGE, |k| {
                (engine[k].t_s, engine[k].omega_radps)
            }),
            run.series("Omega dot reference", GREEN, |k| {
                (reference[k].t_s, reference[k].omega_dot_radps2)
            }),
        ],
        &[],
        false,
    )
}

fn torque_plot(res: &RunResult, dir: &Path) -> Result<()> {
    let run = Samples::of(res);
    let (model, engine) = (run.model, run.engine);
    chart(
        &dir.join("torque.png"),
        "wheel torques (cf. paper Fig. 7)",
        "t (s)",
        "N m",
        vec![
            run.series("tau1 analytic", BLUE, |k| {
                (model[k].t_s, model[k].tau_nm[0])
            })
            .thick(),
            run.series("tau2 analytic", GREEN, |k| {
                (model[k].t_s, model[k].tau_nm[1])
            })
            .thick(),
            run.series("tau1 engine", ORANGE, |k| {
                (engine[k].t_s, engine[k].tau_applied_nm[0])
            }),
            run.series("tau2 engine", PURPLE, |k| {
                (engine[k].t_s, engine[k].tau_applied_nm[1])
            }),
        ],
        &[],
        false,
    )
}

/// The predicted slip intervals of both wheels, for shading.
fn predicted_slip(res: &RunResult) -> Vec<Interval> {
    res.analytic
        .prediction
        .slip_intervals
        .iter()
        .flatten()
        .copied()
        .collect()
}

fn eta_plot(res: &RunResult, dir: &Path) -> Result<()> {
    let run = Samples::of(res);
    let (model, engine) = (run.model, run.engine);
    chart(
        &dir.join("eta.png"),
        "friction utilisation: predicted thick, engine thin (predicted slip shaded)",
        "t (s)",
        "eta = |F| / (mu N)",
        vec![
            run.series("eta1 predicted", BLUE, |k| {
                (model[k].t_s, model[k].eta[0].min(5.0))
            })
            .thick(),
            run.series("eta2 predicted", GREEN, |k| {
                (model[k].t_s, model[k].eta[1].min(5.0))
            })
            .thick(),
            run.series("eta1 engine", ORANGE, |k| {
                (engine[k].t_s, engine[k].eta[0].min(5.0))
            }),
            run.series("eta2 engine", PURPLE, |k| {
                (engine[k].t_s, engine[k].eta[1].min(5.0))
            }),
        ],
        &predicted_slip(res),
        false,
    )
}

fn slip_plot(res: &RunResult, dir: &Path) -> Result<()> {
    let run = Samples::of(res);
    let (reference, engine) = (run.reference, run.engine);
    let slip = &res.scenario.slip;
    chart(
        &dir.join("slip.png"),
        "engine slip speed at the contact points",
        "t (s)",
        "m/s",
        vec![
            run.series(WHEEL_NAMES[0], BLUE, |k| {
                (engine[k].t_s, engine[k].slip_speed_mps[0])
            }),
            run.series(WHEEL_NAMES[1], GREEN, |k| {
                (engine[k].t_s, engine[k].slip_speed_mps[1])
            }),
            run.series("threshold", BLACK, |k| {
                (engine[k].t_s, slip.threshold_mps(reference[k].v_mps))
            }),
        ],
        &predicted_slip(res),
        false,
    )
}
