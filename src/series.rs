//! Time intervals of a boolean series (slip intervals, lift-off intervals).

use serde::Serialize;

/// Most points a drawn line gets: a PNG plot's series, the recording's static lines.
pub(crate) const MAX_DRAWN_POINTS: usize = 4000;

/// The stride that takes a line of `len` points down to at most `most`: ⌈len / most⌉, at least
/// 1 (the one rule for the plots, the recording's lines and its map).
pub(crate) fn stride(len: usize, most: usize) -> usize {
    len.div_ceil(most.max(1)).max(1)
}

/// The stride of a series sampled every `dt_s` that shows it about every `period_s`: the
/// nearest whole number of samples, at least 1 (the one rule for the recording's time series
/// and frames and the plan's rows).
pub(crate) fn samples_per_period(period_s: f64, dt_s: f64) -> usize {
    ((period_s / dt_s).round() as usize).max(1)
}

/// A closed time interval, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// Start, s.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

impl Interval {
    /// Duration, s.
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }
}

/// The maximal runs of `true` in `mask` sampled at times `t_s`, as intervals, keeping those of
/// at least `min_duration_s`.
pub(crate) fn intervals(t_s: &[f64], mask: &[bool], min_duration_s: f64) -> Vec<Interval> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    for i in 0..=mask.len() {
        let on = i < mask.len() && mask[i];
        match (on, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                let iv = Interval {
                    start_s: t_s[s],
                    end_s: t_s[i - 1],
                };
                if iv.duration_s() >= min_duration_s {
                    out.push(iv);
                }
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// Total length of the intersection of two sorted interval lists, s.
pub(crate) fn overlap_s(a: &[Interval], b: &[Interval]) -> f64 {
    let mut total = 0.0;
    for x in a {
        for y in b {
            let lo = x.start_s.max(y.start_s);
            let hi = x.end_s.min(y.end_s);
            if hi > lo {
                total += hi - lo;
            }
        }
    }
    total
}

/// Total length of a list of disjoint intervals, s.
pub(crate) fn total_s(a: &[Interval]) -> f64 {
    a.iter().map(Interval::duration_s).sum()
}

/// `angle_rad` moved by whole turns to within half a turn of `prev_rad` (heading unwrapping).
pub(crate) fn unwrap_near(prev_rad: f64, angle_rad: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    prev_rad + (angle_rad - prev_rad + PI).rem_euclid(TAU) - PI
}

/// Root mean square of `v` (0 for none).
pub(crate) fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_keep_runs_at_least_min_duration_long_and_close_at_the_end() {
        let t: Vec<f64> = (0..10).map(|k| k as f64 * 0.01).collect();
        let mask = [
            false, true, true, false, true, false, true, true, true, true,
        ];
        let got = intervals(&t, &mask, 0.005);
        // A run spans first to last sample: the single sample at 0.04 s lasts 0 s, under 5 ms; the
        // last run closes at the end of the series.
        assert_eq!(got.len(), 2, "{got:?}");
        assert!((got[0].start_s - 0.01).abs() < 1e-12);
        assert!((got[1].start_s - 0.06).abs() < 1e-12);
        assert!((got[1].end_s - 0.09).abs() < 1e-12);
        assert!(intervals(&t, &[false; 10], 0.0).is_empty());
    }

    #[test]
    fn overlap_and_total_of_interval_sets() {
        let a = [
            Interval {
                start_s: 0.0,
                end_s: 1.0,
            },
            Interval {
                start_s: 2.0,
                end_s: 3.0,
            },
        ];
        let b = [Interval {
            start_s: 0.5,
            end_s: 2.5,
        }];
        assert!((overlap_s(&a, &b) - 1.0).abs() < 1e-12);
        assert!((total_s(&a) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn rms_of_nothing_is_zero_and_of_a_constant_its_magnitude() {
        assert_eq!(rms(std::iter::empty()), 0.0);
        assert!((rms([-2.0, 2.0, -2.0].into_iter()) - 2.0).abs() < 1e-15);
    }
}
