//! The contacts' drift below the slip threshold: what the engine's wheels slide while no slip
//! interval is open, accumulated as the steps go by.

use serde::Serialize;

use crate::series::RunState;
use crate::trajectory::Sample;

/// The contact points' drift below the slip threshold, per wheel: what the engine's wheels
/// slide while no slip interval is open.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Creep {
    /// Distance the contact point slid outside the engine slip intervals, m.
    pub distance_m: f64,
    /// Its mean contact-point speed there, m/s.
    pub mean_speed_mps: f64,
    /// The distance over what the wheel rolled there (the reference's wheel ground speed
    /// |V ∓ l Ω| integrated), 0 when it did not roll.
    pub fraction_of_rolled: f64,
}

/// [`Creep`] of one wheel, accumulated as the steps go by: a step inside an engine slip
/// interval does not count, and whether a slip run becomes an interval is known only once it
/// lasts `min_duration_s`, so the steps of a run still too short wait in `pending` (at most
/// `min_duration_s` of them) and count, in order, if it ends short.
#[derive(Debug, Clone, Default)]
pub(super) struct CreepSum {
    side: f64,
    half_track_m: f64,
    dt_s: f64,
    distance_m: f64,
    rolled_m: f64,
    n: usize,
    /// (slid, rolled) of the steps of the open, still short, slip run, m.
    pending: Vec<(f64, f64)>,
}

impl CreepSum {
    /// Wheel `w` (0 = left), half track `half_track_m`, step `dt_s`.
    pub(crate) fn new(w: usize, half_track_m: f64, dt_s: f64) -> Self {
        CreepSum {
            side: if w == 0 { -1.0 } else { 1.0 },
            half_track_m,
            dt_s,
            ..CreepSum::default()
        }
    }

    /// The step's contact-point slip speed `slip_speed_mps`, the reference sample `r`, and what
    /// the slip tracker made of the step.
    pub(crate) fn push(&mut self, slip_speed_mps: f64, r: &Sample, state: RunState) {
        let slid = slip_speed_mps.abs() * self.dt_s;
        let rolled = (r.v_mps + self.side * self.half_track_m * r.omega_radps).abs() * self.dt_s;
        match state {
            RunState::Off => self.add(slid, rolled),
            RunState::ClosedShort => {
                self.flush();
                self.add(slid, rolled);
            }
            RunState::Pending => self.pending.push((slid, rolled)),
            RunState::Kept => self.pending.clear(),
        }
    }

    fn add(&mut self, slid: f64, rolled: f64) {
        self.distance_m += slid;
        self.rolled_m += rolled;
        self.n += 1;
    }

    fn flush(&mut self) {
        for (slid, rolled) in std::mem::take(&mut self.pending) {
            self.add(slid, rolled);
        }
    }

    /// The creep; `open_run_dropped`: the series ended inside a slip run too short to count.
    pub(crate) fn finish(mut self, open_run_dropped: bool) -> Creep {
        if open_run_dropped {
            self.flush();
        }
        Creep::of_sums(self.distance_m, self.rolled_m, self.n, self.dt_s)
    }
}

impl Creep {
    /// The creep of `n` counted steps of `dt_s` that slid `distance_m` while rolling `rolled_m`.
    fn of_sums(distance_m: f64, rolled_m: f64, n: usize, dt_s: f64) -> Creep {
        Creep {
            distance_m,
            mean_speed_mps: if n > 0 {
                distance_m / (n as f64 * dt_s)
            } else {
                0.0
            },
            fraction_of_rolled: if rolled_m > 0.0 {
                distance_m / rolled_m
            } else {
                0.0
            },
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::series::Interval;

    /// `n` samples 0.1 s and 1 cm apart on a straight line.
    pub(in crate::compare) fn reference(n: usize) -> Vec<Sample> {
        (0..n)
            .map(|k| Sample {
                t_s: k as f64 * 0.1,
                s_m: k as f64 * 0.01,
                x_m: k as f64 * 0.01,
                y_m: 0.0,
                theta_rad: 0.0,
                kappa_1pm: 0.0,
                dkappa_ds_1pm2: 0.0,
                v_mps: 0.1,
                v_dot_mps2: 0.0,
                omega_radps: 0.0,
                omega_dot_radps2: 0.0,
            })
            .collect()
    }

    /// The creep of stored series, as the comparison computed it before it streamed: every step
    /// outside the engine's slip intervals counts.
    fn stored_creep(
        slip_mps: &[f64],
        reference: &[Sample],
        slip: &[Interval],
        dt_s: f64,
        half_track_m: f64,
    ) -> Creep {
        let (mut distance_m, mut rolled_m, mut n) = (0.0, 0.0, 0usize);
        for (s, r) in slip_mps.iter().zip(reference) {
            if slip.iter().any(|i| r.t_s >= i.start_s && r.t_s <= i.end_s) {
                continue;
            }
            distance_m += s.abs() * dt_s;
            rolled_m += (r.v_mps + half_track_m * r.omega_radps).abs() * dt_s;
            n += 1;
        }
        Creep::of_sums(distance_m, rolled_m, n, dt_s)
    }

    #[test]
    fn the_streamed_creep_is_the_stored_series_creep_to_the_bit() {
        let dt = 0.01;
        let mut r = reference(60);
        for (k, x) in r.iter_mut().enumerate() {
            x.t_s = k as f64 * dt;
            x.omega_radps = 0.1 * (k as f64).sin();
        }
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        for case in 0..100 {
            let slip: Vec<f64> = (0..r.len())
                .map(|_| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    if x.is_multiple_of(4) {
                        0.2 + (x % 7) as f64 * 0.01
                    } else {
                        (x % 5) as f64 * 1e-4
                    }
                })
                .collect();
            let threshold = 0.1;
            let min_s = [0.0, 0.02, 0.05][case % 3];
            let mut tracker = crate::series::IntervalTracker::new(min_s);
            let mut sum = CreepSum::new(1, 0.2, dt);
            for (s, x) in slip.iter().zip(&r) {
                let state = tracker.push(x.t_s, *s > threshold, || ());
                sum.push(*s, x, state);
            }
            let (runs, dropped) = tracker.finish();
            let got = sum.finish(dropped);
            let ivs: Vec<Interval> = runs.into_iter().map(|(iv, ())| iv).collect();
            let want = stored_creep(&slip, &r, &ivs, dt, 0.2);
            assert_eq!(got, want, "case {case}");
        }
    }
}
