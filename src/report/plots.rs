//! PNG plots (plotters, bitmap backend, an embedded DejaVu Sans font).

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::pipeline::RunResult;
use crate::series::Interval;
use crate::trajectory::PathFeatureKind;

static FONT: Once = Once::new();
const FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
const MAX_POINTS: usize = 4000;

fn register_font() {
    FONT.call_once(|| {
        // The bytes are a valid TTF shipped with the crate; failure here is a build defect.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT_BYTES);
    });
}

struct Series {
    name: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
}

fn decimate(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let step = points.len().div_ceil(MAX_POINTS).max(1);
    points
        .into_iter()
        .step_by(step)
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect()
}

fn bounds(series: &[Series]) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(a, b) in &s.points {
            x = (x.0.min(a), x.1.max(a));
            y = (y.0.min(b), y.1.max(b));
        }
    }
    if !x.0.is_finite() {
        x = (0.0, 1.0);
    }
    if !y.0.is_finite() {
        y = (0.0, 1.0);
    }
    let pad = |(lo, hi): (f64, f64)| {
        let d = (hi - lo).abs().max(1e-9) * 0.05;
        (lo - d, hi + d)
    };
    (pad(x), pad(y))
}

fn chart(
    path: &Path,
    title: &str,
    xl: &str,
    yl: &str,
    series: Vec<Series>,
    shade: &[Interval],
    equal: bool,
) -> Result<()> {
    register_font();
    let io = |e: &dyn std::fmt::Display| Error::write(path, format!("plot: {e}"));
    let root = BitMapBackend::new(path, (1100, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| io(&e))?;
    let ((mut x0, mut x1), (mut y0, mut y1)) = bounds(&series);
    if equal {
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let half = 0.5 * (x1 - x0).max((y1 - y0) * 1100.0 / 650.0);
        (x0, x1) = (cx - half, cx + half);
        let half_y = half * 650.0 / 1100.0;
        (y0, y1) = (cy - half_y, cy + half_y);
    }
    let mut c = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| io(&e))?;
    c.configure_mesh()
        .x_desc(xl)
        .y_desc(yl)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| io(&e))?;
    for iv in shade {
        c.draw_series(std::iter::once(Rectangle::new(
            [(iv.start_s, y0), (iv.end_s, y1)],
            RGBColor(255, 200, 200).mix(0.5).filled(),
        )))
        .map_err(|e| io(&e))?;
    }
    // Unnamed series get no legend entry; empty named ones add only a legend entry.
    for s in series {
        let color = s.color;
        let drawn = c
            .draw_series(LineSeries::new(s.points, color.stroke_width(2)))
            .map_err(|e| io(&e))?;
        if !s.name.is_empty() {
            drawn.label(s.name).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| io(&e))?;
    root.present().map_err(|e| io(&e))?;
    Ok(())
}

const BLUE: RGBColor = RGBColor(40, 90, 220);
const ORANGE: RGBColor = RGBColor(240, 130, 20);
const GREEN: RGBColor = RGBColor(30, 150, 60);
const PURPLE: RGBColor = RGBColor(140, 60, 170);

/// Writes `path.png`, `omega.png`, `torque.png`, `eta.png` and `slip.png` into `dir`.
pub fn write_plots(res: &RunResult, dir: &Path) -> Result<()> {
    let r = &res.analytic.reference.samples;
    let d = &res.analytic.prediction.samples;
    let e = &res.engine.steps;
    let n = e.len().min(r.len()).min(d.len());
    let ser = |name: &str, color: RGBColor, f: &dyn Fn(usize) -> (f64, f64)| Series {
        name: name.into(),
        points: decimate((0..n).map(f).collect()),
        color,
    };
    // Path (Fig. 4), with the marked points as short crosses.
    let mut path_series = vec![
        ser("reference path", BLUE, &|k| (r[k].x_m, r[k].y_m)),
        ser("engine track", ORANGE, &|k| {
            (e[k].position_m[0], e[k].position_m[1])
        }),
    ];
    for (kind, color, name) in [
        (PathFeatureKind::Waypoint, BLACK, "waypoints B_i"),
        (PathFeatureKind::Inflexion, GREEN, "inflexions (kappa = 0)"),
        (
            PathFeatureKind::CurvatureExtremum,
            PURPLE,
            "curvature extrema",
        ),
    ] {
        let mut pts = Vec::new();
        for f in res.analytic.features.iter().filter(|f| f.kind == kind) {
            let h = 0.04;
            pts.extend([
                (f.x_m - h, f.y_m),
                (f.x_m + h, f.y_m),
                (f.x_m, f.y_m),
                (f.x_m, f.y_m + h),
                (f.x_m, f.y_m - h),
                (f.x_m, f.y_m),
                (f64::NAN, f64::NAN),
            ]);
        }
        if !pts.is_empty() {
            // Split into separate crosses by drawing each as its own short polyline.
            for cross in pts.split(|p| p.0.is_nan()) {
                if !cross.is_empty() {
                    path_series.push(Series {
                        name: String::new(),
                        points: cross.to_vec(),
                        color,
                    });
                }
            }
            path_series.push(Series {
                name: name.into(),
                points: Vec::new(),
                color,
            });
        }
    }
    chart(
        &dir.join("path.png"),
        "path: reference and engine (cf. paper Fig. 4)",
        "x (m)",
        "y (m)",
        path_series,
        &[],
        true,
    )?;
    chart(
        &dir.join("omega.png"),
        "yaw rate and yaw acceleration (cf. paper Fig. 6)",
        "t (s)",
        "rad/s, rad/s^2",
        vec![
            ser("Omega reference", BLUE, &|k| (r[k].t_s, r[k].omega_radps)),
            ser("Omega engine", ORANGE, &|k| (e[k].t_s, e[k].omega_radps)),
            ser("Omega dot reference", GREEN, &|k| {
                (r[k].t_s, r[k].omega_dot_radps2)
            }),
        ],
        &[],
        false,
    )?;
    chart(
        &dir.join("torque.png"),
        "wheel torques (cf. paper Fig. 7)",
        "t (s)",
        "N m",
        vec![
            ser("tau1 analytic", BLUE, &|k| (d[k].t_s, d[k].tau_nm[0])),
            ser("tau2 analytic", GREEN, &|k| (d[k].t_s, d[k].tau_nm[1])),
            ser("tau1 engine", ORANGE, &|k| {
                (e[k].t_s, e[k].tau_applied_nm[0])
            }),
            ser("tau2 engine", PURPLE, &|k| {
                (e[k].t_s, e[k].tau_applied_nm[1])
            }),
        ],
        &[],
        false,
    )?;
    let shade: Vec<Interval> = res
        .analytic
        .prediction
        .slip_intervals
        .iter()
        .flatten()
        .copied()
        .collect();
    chart(
        &dir.join("eta.png"),
        "friction utilisation (predicted slip shaded)",
        "t (s)",
        "eta = |F| / (mu N)",
        vec![
            ser("eta1 predicted", BLUE, &|k| {
                (d[k].t_s, d[k].eta[0].min(5.0))
            }),
            ser("eta2 predicted", GREEN, &|k| {
                (d[k].t_s, d[k].eta[1].min(5.0))
            }),
            ser("eta1 engine", ORANGE, &|k| (e[k].t_s, e[k].eta[0].min(5.0))),
            ser("eta2 engine", PURPLE, &|k| (e[k].t_s, e[k].eta[1].min(5.0))),
        ],
        &shade,
        false,
    )?;
    let slip = &res.scenario.slip;
    chart(
        &dir.join("slip.png"),
        "engine slip speed at the contact points",
        "t (s)",
        "m/s",
        vec![
            ser("left", BLUE, &|k| (e[k].t_s, e[k].slip_speed_mps[0])),
            ser("right", GREEN, &|k| (e[k].t_s, e[k].slip_speed_mps[1])),
            ser("threshold", BLACK, &|k| {
                (e[k].t_s, slip.threshold_mps(r[k].v_mps))
            }),
        ],
        &shade,
        false,
    )
}

const PALETTE: [RGBColor; 6] = [
    BLUE,
    ORANGE,
    GREEN,
    PURPLE,
    RGBColor(200, 40, 40),
    RGBColor(90, 90, 90),
];

/// A line chart of named (x, y) series, for sweeps.
pub fn xy_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: Vec<(String, Vec<(f64, f64)>)>,
) -> Result<()> {
    let series = series
        .into_iter()
        .enumerate()
        .map(|(k, (name, points))| Series {
            name,
            points,
            color: PALETTE[k % PALETTE.len()],
        })
        .collect();
    chart(path, title, x_label, y_label, series, &[], false)
}
