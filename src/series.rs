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
/// at least `min_duration_s` (stored series: what [`IntervalTracker`] must match).
#[cfg(test)]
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

/// Most samples of a run kept in memory per series (the reference, the prediction, the engine's
/// steps): a longer run keeps every [`keep_stride`]-th sample (and the last) for the plots, the
/// recording and the reports, while its time series, metrics and verdicts are computed from
/// every sample as the run goes. 2¹⁷ samples: 131 s at 1 ms, longer than every shipped scenario.
pub const MAX_KEPT_SAMPLES: usize = 1 << 17;

/// The stride at which a run of `count` samples is kept: 1 up to [`MAX_KEPT_SAMPLES`].
pub(crate) fn keep_stride(count: usize) -> usize {
    stride(count, MAX_KEPT_SAMPLES)
}

/// Whether sample `k` of `count` is kept at `stride`: every `stride`-th one and the last.
pub(crate) fn kept(k: usize, count: usize, stride: usize) -> bool {
    k.is_multiple_of(stride) || k + 1 == count
}

/// [`intervals`] one sample at a time: the same runs, closed as they end, with `P` (what the
/// caller wants to remember of a run's first sample) kept beside each.
#[derive(Debug, Clone)]
pub(crate) struct IntervalTracker<P> {
    min_duration_s: f64,
    /// The open run: its first sample's time and payload, and its last sample's time.
    open: Option<(f64, P, f64)>,
    /// The closed runs of at least `min_duration_s`, with their first sample's payload.
    kept: Vec<(Interval, P)>,
}

/// What [`IntervalTracker::push`] did with a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RunState {
    /// Outside any run.
    Off,
    /// Inside a run not yet known to last `min_duration_s`.
    Pending,
    /// Inside a run that lasts at least `min_duration_s` (it will be kept).
    Kept,
    /// The sample ends a run that was too short (the sample itself is outside any run).
    ClosedShort,
}

impl<P: Copy> IntervalTracker<P> {
    /// No runs yet; runs shorter than `min_duration_s` are dropped.
    pub(crate) fn new(min_duration_s: f64) -> Self {
        IntervalTracker {
            min_duration_s,
            open: None,
            kept: Vec::new(),
        }
    }

    /// The next sample, at `t_s`, in a run (`on`) or not.
    pub(crate) fn push(&mut self, t_s: f64, on: bool, payload: impl FnOnce() -> P) -> RunState {
        match (on, self.open) {
            (true, None) => {
                self.open = Some((t_s, payload(), t_s));
                self.open_state()
            }
            (true, Some((start, p, _))) => {
                self.open = Some((start, p, t_s));
                self.open_state()
            }
            (false, Some(_)) => {
                if self.close() {
                    RunState::Off
                } else {
                    RunState::ClosedShort
                }
            }
            (false, None) => RunState::Off,
        }
    }

    fn open_state(&self) -> RunState {
        match self.open {
            Some((start, _, end)) if end - start >= self.min_duration_s => RunState::Kept,
            Some(_) => RunState::Pending,
            None => RunState::Off,
        }
    }

    /// Closes the open run; whether it was kept.
    fn close(&mut self) -> bool {
        let Some((start_s, p, end_s)) = self.open.take() else {
            return false;
        };
        let iv = Interval { start_s, end_s };
        let keep = iv.duration_s() >= self.min_duration_s;
        if keep {
            self.kept.push((iv, p));
        }
        keep
    }

    /// Ends the series: the open run closes at its last sample. Gives the kept runs, and
    /// whether the open run (if any) was dropped as too short.
    pub(crate) fn finish(mut self) -> (Vec<(Interval, P)>, bool) {
        let had_open = self.open.is_some();
        let kept = self.close();
        (self.kept, had_open && !kept)
    }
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

    /// Deterministic pseudo-random masks (runs of every length, the series ending inside a run
    /// or not).
    fn masks() -> Vec<Vec<bool>> {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        (0..200)
            .map(|m| {
                (0..(m % 37 + 1))
                    .map(|_| {
                        x ^= x << 13;
                        x ^= x >> 7;
                        x ^= x << 17;
                        !x.is_multiple_of(3)
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn the_interval_tracker_gives_the_stored_series_intervals() {
        for mask in masks() {
            let t: Vec<f64> = (0..mask.len()).map(|k| k as f64 * 0.01).collect();
            for min_s in [0.0, 0.005, 0.02, 0.05] {
                let mut tracker = IntervalTracker::new(min_s);
                for (k, on) in mask.iter().enumerate() {
                    tracker.push(t[k], *on, || k);
                }
                let (runs, _) = tracker.finish();
                let want = intervals(&t, &mask, min_s);
                let got: Vec<Interval> = runs.iter().map(|(iv, _)| *iv).collect();
                assert_eq!(got, want, "{mask:?} {min_s}");
                // Each run remembers its first sample.
                for (iv, k) in &runs {
                    assert_eq!(t[*k], iv.start_s);
                }
            }
        }
    }

    #[test]
    fn a_long_run_keeps_every_strideth_sample_and_the_last() {
        assert_eq!(keep_stride(MAX_KEPT_SAMPLES), 1);
        assert_eq!(keep_stride(MAX_KEPT_SAMPLES + 1), 2);
        let count = 10;
        let kept: Vec<usize> = (0..count).filter(|k| kept(*k, count, 4)).collect();
        assert_eq!(kept, vec![0, 4, 8, 9]);
    }
}
