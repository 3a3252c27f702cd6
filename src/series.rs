//! Time intervals of a boolean series (slip intervals, lift-off intervals).

use serde::Serialize;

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
pub fn intervals(t_s: &[f64], mask: &[bool], min_duration_s: f64) -> Vec<Interval> {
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
pub fn overlap_s(a: &[Interval], b: &[Interval]) -> f64 {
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
pub fn total_s(a: &[Interval]) -> f64 {
    a.iter().map(Interval::duration_s).sum()
}
