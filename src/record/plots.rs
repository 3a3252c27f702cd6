//! The recording's time series, grouped into the views of the story, with the limit lines
//! (η = 1, the slip threshold), and where each view's legend goes so it stays off the data.

use std::collections::BTreeMap;

use rerun::external::re_sdk_types::blueprint::components::Corner2D;
use rerun::{RecordingStream, RecordingStreamResult, TimeColumn};

use super::TIMELINE;
use super::paths::{ETA_LIMIT, LIMIT, PLOTS, SLIP_THRESHOLD, Style};
use crate::pipeline::RunResult;

/// Period of the time-series rows, s.
pub(super) const SERIES_PERIOD_S: f64 = 0.005;

/// The values of one plot group (every series of one view), for its axis and legend.
#[derive(Debug, Clone, Default)]
pub(super) struct GroupValues {
    /// Sample times, s (shared by every series of the run).
    pub times_s: Vec<f64>,
    /// Each series' values at those times.
    pub series: Vec<Vec<f64>>,
    /// A value the axis must show (0 for loads, 1 for η), if any.
    pub must_show: Vec<f64>,
    /// Share of the samples at each end of the value distribution the axis may leave out.
    pub tail_share: f64,
}

/// The tails a robust axis leaves out, per end.
pub(super) const ROBUST_TAIL_SHARE: f64 = 0.005;

/// How a plot view is set up: the value range and the legend corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PlotLayout {
    /// Value axis range (low, high), in the series' unit.
    pub range: [f64; 2],
    /// Where the legend goes; `None` hides it (too many entries to fit beside the data: the
    /// view's title carries the colour key instead).
    pub legend: Option<Corner2D>,
}

/// The group of a plot path `plots/<group>/<series>`.
pub(super) fn group_of(path: &str) -> &str {
    path.split('/').nth(1).unwrap_or("")
}

/// Logs every series (with the η = 1 line and the slip threshold) and returns each group's
/// values.
pub(super) fn log_series(
    rec: &RecordingStream,
    res: &RunResult,
) -> RecordingStreamResult<BTreeMap<String, GroupValues>> {
    let reference = &res.analytic.reference.samples;
    let steps = &res.engine.steps;
    let dyns = &res.analytic.prediction.samples;
    let n = steps.len().min(reference.len()).min(dyns.len());
    let every = crate::series::samples_per_period(SERIES_PERIOD_S, res.scenario.trajectory.dt_s);
    let idx: Vec<usize> = (0..n).step_by(every).collect();
    let times: Vec<f64> = idx.iter().map(|&k| steps[k].t_s).collect();
    let mut groups: BTreeMap<String, GroupValues> = BTreeMap::new();
    for spec in PLOTS {
        let values: Vec<f64> = idx
            .iter()
            .map(|&k| (spec.value)(&reference[k], &dyns[k], &steps[k]))
            .collect();
        send_series(rec, spec.path, spec.name, spec.style, &times, &values)?;
        push(&mut groups, spec.path, &times, values);
    }
    let threshold: Vec<f64> = idx
        .iter()
        .map(|&k| res.scenario.slip.threshold_mps(reference[k].v_mps))
        .collect();
    let name = "slip threshold";
    send_series(rec, SLIP_THRESHOLD, name, LIMIT, &times, &threshold)?;
    push(&mut groups, SLIP_THRESHOLD, &times, threshold);
    let one = vec![1.0; times.len()];
    send_series(rec, ETA_LIMIT, "η = 1 (slip)", LIMIT, &times, &one)?;
    push(&mut groups, ETA_LIMIT, &times, one);
    for (group, floor) in [
        ("eta", [0.0, 1.0].as_slice()),
        ("slip_speed", &[0.0]),
        ("normal_load", &[0.0]),
    ] {
        if let Some(g) = groups.get_mut(group) {
            g.must_show.extend_from_slice(floor);
        }
    }
    // Torques and loads jump while the engine settles and stops; their axes show the body of
    // the run (the 0.5 % tails left out). η and slip speed show everything: peaks are the story.
    for group in ["torque", "normal_load", "speed", "yaw_rate", "yaw_accel"] {
        if let Some(g) = groups.get_mut(group) {
            g.tail_share = ROBUST_TAIL_SHARE;
        }
    }
    Ok(groups)
}

fn push(groups: &mut BTreeMap<String, GroupValues>, path: &str, times: &[f64], values: Vec<f64>) {
    let g = groups.entry(group_of(path).to_string()).or_default();
    if g.times_s.is_empty() {
        g.times_s = times.to_vec();
    }
    g.series.push(values);
}

fn send_series(
    rec: &RecordingStream,
    path: &str,
    name: &str,
    style: Style,
    times_s: &[f64],
    values: &[f64],
) -> RecordingStreamResult<()> {
    let [r, g, b] = style.rgb;
    rec.log_static(
        path,
        &rerun::SeriesLines::new()
            .with_names([name])
            .with_colors([rerun::Color::from_rgb(r, g, b)])
            .with_widths([style.width_pt]),
    )?;
    let time = TimeColumn::new_duration_secs(TIMELINE, times_s.iter().copied());
    let values: Vec<f64> = values
        .iter()
        .map(|&v| if v.is_finite() { v } else { f64::NAN })
        .collect();
    rec.send_columns(
        path,
        [time],
        rerun::Scalars::new(values).columns_of_unit_batches()?,
    )?;
    Ok(())
}

/// Share of a plot's width a legend takes.
const LEGEND_WIDTH_SHARE: f64 = 0.25;
/// Height of a plot's data area in the default layout, UI points.
const PLOT_HEIGHT_PT: f64 = 200.0;
/// Height of one legend entry and of the legend's frame, UI points.
const LEGEND_ROW_PT: f64 = 20.0;
const LEGEND_FRAME_PT: f64 = 12.0;
/// Most legend entries shown; a larger legend would take most of the plot's height.
pub(super) const MAX_LEGEND_ENTRIES: usize = 3;

/// Share of the plot's height a legend of `entries` takes.
fn legend_height_share(entries: usize) -> f64 {
    ((entries as f64 * LEGEND_ROW_PT + LEGEND_FRAME_PT) / PLOT_HEIGHT_PT).min(0.9)
}
/// Margin added above and below the data, as a share of its span.
const PAD_SHARE: f64 = 0.06;

/// The value range of a group (its data and the values it must show, padded), and the corner
/// with the fewest samples under a legend; when that corner is not empty the range grows
/// towards it so the legend sits over blank space.
pub(super) fn plot_layout(g: &GroupValues) -> PlotLayout {
    let [data_lo, data_hi] = quantile_range(g);
    let (mut lo, mut hi) = g
        .must_show
        .iter()
        .fold((data_lo, data_hi), |(a, b), &v| (a.min(v), b.max(v)));
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (0.0, 1.0);
    }
    let mut span = hi - lo;
    if span <= 0.0 {
        span = (0.2 * lo.abs().max(hi.abs())).max(1e-6);
    }
    let range = [lo - PAD_SHARE * span, hi + PAD_SHARE * span];
    if g.series.len() > MAX_LEGEND_ENTRIES {
        return PlotLayout {
            range,
            legend: None,
        };
    }
    let (corner, count) = quietest_corner(g, range);
    if count == 0 {
        return PlotLayout {
            range,
            legend: Some(corner),
        };
    }
    // Grow the range so the legend's share of the height lies beyond the data.
    let share = legend_height_share(g.series.len());
    let grow = (range[1] - range[0]) * share / (1.0 - share);
    let range = match corner {
        Corner2D::LeftTop | Corner2D::RightTop => [range[0], range[1] + grow],
        _ => [range[0] - grow, range[1]],
    };
    PlotLayout {
        range,
        legend: Some(corner),
    }
}

/// The smallest and largest finite values of `g` once `g.tail_share` of the samples are left
/// out at each end (infinite when there are none).
fn quantile_range(g: &GroupValues) -> [f64; 2] {
    let mut v: Vec<f64> = g
        .series
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    if v.is_empty() {
        return [f64::INFINITY, f64::NEG_INFINITY];
    }
    v.sort_by(f64::total_cmp);
    let cut = ((v.len() as f64 * g.tail_share.clamp(0.0, 0.49)).floor() as usize).min(v.len() - 1);
    [v[cut], v[v.len() - 1 - cut]]
}

/// The corner with the fewest samples inside a legend-sized box, and that count (ties go to
/// the top right, then top left, bottom right, bottom left).
fn quietest_corner(g: &GroupValues, range: [f64; 2]) -> (Corner2D, usize) {
    [
        Corner2D::RightTop,
        Corner2D::LeftTop,
        Corner2D::RightBottom,
        Corner2D::LeftBottom,
    ]
    .into_iter()
    .map(|c| (c, corner_count(g, range, c)))
    .min_by_key(|&(_, n)| n)
    .expect("four corners")
}

/// How many samples of `g` a legend in `corner` would cover, with the value axis on `range`.
fn corner_count(g: &GroupValues, range: [f64; 2], corner: Corner2D) -> usize {
    let (t0, t1) = match (g.times_s.first(), g.times_s.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        _ => (0.0, 1.0),
    };
    let (w_share, h_share) = (LEGEND_WIDTH_SHARE, legend_height_share(g.series.len()));
    let right = matches!(corner, Corner2D::RightTop | Corner2D::RightBottom);
    let top = matches!(corner, Corner2D::RightTop | Corner2D::LeftTop);
    let mut n = 0;
    for series in &g.series {
        for (&t, &v) in g.times_s.iter().zip(series) {
            let ft = (t - t0) / (t1 - t0);
            let fv = (v - range[0]) / (range[1] - range[0]);
            let in_t = if right {
                ft >= 1.0 - w_share
            } else {
                ft <= w_share
            };
            let in_v = if top {
                fv >= 1.0 - h_share
            } else {
                fv <= h_share
            };
            n += usize::from(in_t && in_v && v.is_finite());
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    fn group(values: Vec<f64>) -> GroupValues {
        GroupValues {
            times_s: (0..values.len()).map(|k| k as f64).collect(),
            series: vec![values],
            must_show: Vec::new(),
            tail_share: 0.0,
        }
    }

    #[test]
    fn a_rising_line_puts_the_legend_top_left() {
        let l = plot_layout(&group((0..100).map(f64::from).collect()));
        assert_eq!(l.legend, Some(Corner2D::LeftTop));
        assert!(l.range[0] < 0.0 && l.range[1] > 99.0);
    }

    #[test]
    fn the_legend_corner_is_free_of_data_after_layout() {
        let shapes: Vec<Vec<f64>> = vec![
            (0..100)
                .map(|k| ((k as f64 - 50.0) / 50.0).powi(2) * 10.0)
                .collect(),
            (0..100).map(|k| (k as f64 * 0.3).sin()).collect(),
            vec![1.0; 100],
        ];
        for values in shapes {
            let g = group(values);
            let l = plot_layout(&g);
            let corner = l.legend.expect("one series has a legend");
            assert_eq!(corner_count(&g, l.range, corner), 0, "{l:?}");
        }
    }

    #[test]
    fn a_robust_axis_leaves_out_a_start_spike() {
        let mut values = vec![1.0; 1000];
        values[0] = 100.0;
        let mut g = group(values);
        assert!(plot_layout(&g).range[1] > 100.0);
        g.tail_share = ROBUST_TAIL_SHARE;
        assert!(plot_layout(&g).range[1] < 2.0, "{:?}", plot_layout(&g));
    }

    #[test]
    fn a_crowded_plot_has_no_legend() {
        let mut g = group(vec![0.0; 10]);
        g.series = vec![vec![0.0; 10]; MAX_LEGEND_ENTRIES + 1];
        assert_eq!(plot_layout(&g).legend, None);
    }

    #[test]
    fn eta_shows_the_limit() {
        let mut g = group(vec![0.1, 0.2, 0.3]);
        g.must_show = vec![0.0, 1.0];
        let l = plot_layout(&g);
        assert!(l.range[0] <= 0.0 && l.range[1] >= 1.0, "{l:?}");
    }
}
