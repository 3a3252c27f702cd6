//! A plan given as data instead of waypoints: timed (or untimed) poses from a CSV file, or poses
//! integrated from velocity commands (a bag's `cmd_vel`, read by [`crate::bag`]). The reference
//! is fitted to them ([`super::fit`]).

use std::path::{Path, PathBuf};

use super::spec::{MAX_COORDINATE_M, MAX_CRUISE_SPEED_MPS, MAX_YAW_RATE_RADPS};
use crate::error::{Error, Result};
use crate::units::fmt_num;

/// Most poses a plan may hold (a 30-minute log at 1 kHz).
pub const MAX_PLAN_POSES: usize = 2_000_000;

/// Speeds below this are "not moving" when poses are integrated from commands, m/s (rad/s).
const STILL: f64 = 1e-3;

/// How far a plan must move for its direction of motion to count against its heading, m:
/// well above a logged pose's noise (millimetres).
const REVERSAL_BASE_M: f64 = 0.05;

/// Poses of a plan, in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The file it came from.
    pub file: PathBuf,
    /// Time of each pose from the first, s (`None`: untimed; the scenario's profile times it).
    pub t_s: Option<Vec<f64>>,
    /// Position of the axle midpoint, m.
    pub x_m: Vec<f64>,
    /// Position of the axle midpoint, m.
    pub y_m: Vec<f64>,
    /// Heading, rad, when given.
    pub theta_rad: Option<Vec<f64>>,
    /// Forward speed, m/s, when given (compared with the fitted speed, not used for the fit).
    pub v_mps: Option<Vec<f64>>,
}

impl Plan {
    /// The poses as points.
    pub fn points_m(&self) -> Vec<[f64; 2]> {
        self.x_m
            .iter()
            .zip(&self.y_m)
            .map(|(x, y)| [*x, *y])
            .collect()
    }

    /// A plan from a CSV file's text: a header naming the columns (`t_s`, `x_m`, `y_m`, and
    /// optionally `theta_rad`, `v_mps`, `omega_radps`, in any order; `x_m` and `y_m`
    /// required), then one pose a row. Errors name the file, the row and the column.
    pub fn from_csv(file: &Path, text: &str) -> Result<Plan> {
        const KNOWN: [&str; 6] = ["t_s", "x_m", "y_m", "theta_rad", "v_mps", "omega_radps"];
        let bad = |field: String, m: String| Error::invalid(file, field, m);
        // A spreadsheet's byte-order mark is not part of the first column's name.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = lines
            .next()
            .ok_or_else(|| bad("header".into(), "the file is empty".into()))?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        for (i, n) in names.iter().enumerate() {
            if !KNOWN.contains(n) {
                return Err(bad(
                    format!("header column {}", i + 1),
                    format!(
                        "unknown column '{n}': the columns are {} (units in the names)",
                        KNOWN.join(", ")
                    ),
                ));
            }
            if names[..i].contains(n) {
                return Err(bad(
                    format!("header column {}", i + 1),
                    format!("'{n}' appears twice"),
                ));
            }
        }
        let col = |n: &str| names.iter().position(|c| *c == n);
        let (Some(ix), Some(iy)) = (col("x_m"), col("y_m")) else {
            return Err(bad(
                "header".into(),
                format!("needs the columns x_m and y_m, got '{}'", header.trim()),
            ));
        };
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
        for (line_no, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != names.len() {
                return Err(bad(
                    format!("line {}", line_no + 1),
                    format!("{} cells, the header has {}", cells.len(), names.len()),
                ));
            }
            for (c, cell) in cells.iter().enumerate() {
                let v: f64 = cell.parse().map_err(|_| {
                    bad(
                        format!("line {}, column {}", line_no + 1, names[c]),
                        format!("'{cell}' is not a number"),
                    )
                })?;
                if !v.is_finite() {
                    return Err(bad(
                        format!("line {}, column {}", line_no + 1, names[c]),
                        format!("{cell} is not finite"),
                    ));
                }
                cols[c].push(v);
            }
            if cols[0].len() > MAX_PLAN_POSES {
                return Err(bad(
                    "rows".into(),
                    format!("more than {MAX_PLAN_POSES} poses: thin the plan"),
                ));
            }
        }
        let take = |i: Option<usize>| i.map(|i| cols[i].clone());
        let plan = Plan {
            file: file.to_path_buf(),
            t_s: take(col("t_s")),
            x_m: cols[ix].clone(),
            y_m: cols[iy].clone(),
            theta_rad: take(col("theta_rad")),
            v_mps: take(col("v_mps")),
        };
        plan.checked()
    }

    /// A plan from timed poses (a bag's `nav_msgs/Path`); `t_s` `None` when untimed.
    pub fn from_poses(
        file: &Path,
        t_s: Option<Vec<f64>>,
        x_m: Vec<f64>,
        y_m: Vec<f64>,
        theta_rad: Vec<f64>,
    ) -> Result<Plan> {
        Plan {
            file: file.to_path_buf(),
            t_s,
            x_m,
            y_m,
            theta_rad: Some(theta_rad),
            v_mps: None,
        }
        .checked()
    }

    /// Poses integrated from velocity commands held from each command's time to the next (a
    /// robot's `cmd_vel`), from the pose (0, 0, 0): exact arcs. The last command ends the
    /// motion. A turn in place before the first move or after the last leaves the position
    /// where it is (the reference starts and ends on the path). Refuses a turn in place between
    /// moves and a command that drives backwards (cosim follows a path driven forwards), naming
    /// the command's index and time.
    pub fn from_twists(
        file: &Path,
        t_s: &[f64],
        v_mps: &[f64],
        omega_radps: &[f64],
    ) -> Result<Plan> {
        let bad = |m: String| Error::invalid(file, "trajectory.topic", m);
        let (mut x, mut y, mut th) = (0.0f64, 0.0f64, 0.0f64);
        let (mut xs, mut ys, mut ths) = (vec![x], vec![y], vec![th]);
        let moving = |i: usize| v_mps[i] > STILL;
        let first = (0..v_mps.len()).find(|&i| moving(i)).unwrap_or(v_mps.len());
        let last = (0..v_mps.len()).rev().find(|&i| moving(i)).unwrap_or(0);
        for i in 0..t_s.len().saturating_sub(1) {
            let (v, w) = (v_mps[i], omega_radps[i]);
            if v.abs() > MAX_CRUISE_SPEED_MPS || w.abs() > MAX_YAW_RATE_RADPS {
                return Err(bad(format!(
                    "command {i} (t = {} s) drives at {} m/s and turns at {} rad/s: a plan keeps to the bounds of a waypoint scenario, at most {} m/s (trajectory.cruise_speed_mps) and {} rad/s (trajectory.cruise_yaw_rate_radps)",
                    fmt_num(t_s[i]),
                    fmt_num(v),
                    fmt_num(w),
                    fmt_num(MAX_CRUISE_SPEED_MPS),
                    fmt_num(MAX_YAW_RATE_RADPS)
                )));
            }
            if v < -STILL {
                return Err(bad(format!(
                    "command {i} (t = {} s) drives backwards at {} m/s: cosim follows a path driven forwards",
                    fmt_num(t_s[i]),
                    fmt_num(v)
                )));
            }
            if (first..last).contains(&i) && !moving(i) && w.abs() > STILL {
                return Err(bad(format!(
                    "command {i} (t = {} s) turns in place ({} rad/s at {} m/s): cosim follows a path; split the plan at the turn",
                    fmt_num(t_s[i]),
                    fmt_num(w),
                    fmt_num(v)
                )));
            }
            let dt = t_s[i + 1] - t_s[i];
            let dth = w * dt;
            let (dx, dy) = if dth.abs() < 1e-9 {
                (v * dt * th.cos(), v * dt * th.sin())
            } else {
                let r = v / w;
                (
                    r * ((th + dth).sin() - th.sin()),
                    -r * ((th + dth).cos() - th.cos()),
                )
            };
            x += dx;
            y += dy;
            th += dth;
            xs.push(x);
            ys.push(y);
            ths.push(th);
        }
        Plan {
            file: file.to_path_buf(),
            t_s: Some(t_s.to_vec()),
            x_m: xs,
            y_m: ys,
            theta_rad: Some(ths),
            v_mps: Some(v_mps.to_vec()),
        }
        .checked()
    }

    /// Checks the counts, that the times start at 0 (shifted there) and increase strictly.
    fn checked(mut self) -> Result<Plan> {
        let bad = |field: &str, m: String| Error::invalid(&self.file, field, m);
        if self.x_m.len() < 4 {
            return Err(bad(
                "rows",
                format!("{} poses: a plan needs at least 4", self.x_m.len()),
            ));
        }
        if self.x_m.len() > MAX_PLAN_POSES {
            return Err(bad(
                "rows",
                format!(
                    "{} poses, above {MAX_PLAN_POSES}: thin the plan",
                    self.x_m.len()
                ),
            ));
        }
        let far = self
            .x_m
            .iter()
            .zip(&self.y_m)
            .position(|(x, y)| x.abs() > MAX_COORDINATE_M || y.abs() > MAX_COORDINATE_M);
        if let Some(i) = far {
            return Err(Error::invalid(
                &self.file,
                format!("pose {i}"),
                format!(
                    "({}, {}) m is farther than {} m from the origin in x or y",
                    fmt_num(self.x_m[i]),
                    fmt_num(self.y_m[i]),
                    fmt_num(MAX_COORDINATE_M)
                ),
            ));
        }
        if let Some(t) = &mut self.t_s {
            for i in 1..t.len() {
                if t[i].partial_cmp(&t[i - 1]) != Some(std::cmp::Ordering::Greater) {
                    return Err(Error::invalid(
                        &self.file,
                        format!("pose {i} time"),
                        format!(
                            "t = {} s is not after the previous pose's {} s: time stamps must increase",
                            fmt_num(t[i]),
                            fmt_num(t[i - 1])
                        ),
                    ));
                }
            }
            // A plan keeps to the speed bound of a waypoint scenario.
            for i in 1..t.len() {
                let (dx, dy) = (self.x_m[i] - self.x_m[i - 1], self.y_m[i] - self.y_m[i - 1]);
                let dt = t[i] - t[i - 1];
                let v = dx.hypot(dy) / dt;
                if v > MAX_CRUISE_SPEED_MPS {
                    return Err(Error::invalid(
                        &self.file,
                        format!("pose {i}"),
                        format!(
                            "{} m from the previous pose in {} s is {} m/s, above the {} m/s a scenario may drive (trajectory.cruise_speed_mps)",
                            fmt_num(dx.hypot(dy)),
                            fmt_num(dt),
                            fmt_num(v),
                            fmt_num(MAX_CRUISE_SPEED_MPS)
                        ),
                    ));
                }
            }
            let t0 = t[0];
            t.iter_mut().for_each(|v| *v -= t0);
        }
        if let Some(i) = self
            .v_mps
            .as_ref()
            .and_then(|v| v.iter().position(|v| v.abs() > MAX_CRUISE_SPEED_MPS))
        {
            return Err(Error::invalid(
                &self.file,
                format!("pose {i} v_mps"),
                format!(
                    "{} m/s is above the {} m/s a scenario may drive (trajectory.cruise_speed_mps)",
                    fmt_num(self.v_mps.as_ref().map_or(0.0, |v| v[i])),
                    fmt_num(MAX_CRUISE_SPEED_MPS)
                ),
            ));
        }
        if let Some((i, why)) = self.reversing_at() {
            return Err(Error::invalid(
                &self.file,
                format!("pose {i}"),
                format!(
                    "the plan drives backwards here ({why}): cosim's reference drives its path forwards only; split the plan at its reversals, or give the poses of a forward motion"
                ),
            ));
        }
        Ok(self)
    }

    /// The first pose where the plan drives backwards, and the evidence: a negative `v_mps`,
    /// or headings at both ends that point against the motion (more than 120° between them) to
    /// the next pose at least [`REVERSAL_BASE_M`] away, so that a logged robot standing still in
    /// its own noise, or turning on the spot, is not called reversing (a pose's heading is only
    /// evidence where it is given).
    fn reversing_at(&self) -> Option<(usize, String)> {
        if let Some(v) = &self.v_mps
            && let Some(i) = v.iter().position(|v| *v < -STILL)
        {
            return Some((i, format!("v_mps = {}", fmt_num(v[i]))));
        }
        let th = self.theta_rad.as_ref()?;
        let n = self.x_m.len();
        let mut j = 0;
        for (i, th_i) in th.iter().enumerate() {
            j = j.max(i + 1);
            // The next pose far enough away to give the motion's direction.
            while j < n
                && (self.x_m[j] - self.x_m[i]).hypot(self.y_m[j] - self.y_m[i]) < REVERSAL_BASE_M
            {
                j += 1;
            }
            if j >= n {
                break;
            }
            let motion = (self.y_m[j] - self.y_m[i]).atan2(self.x_m[j] - self.x_m[i]);
            // Both ends' headings against the motion: a pivot turn in place (the heading
            // swinging round before the robot drives off) is not a reversal.
            if (th_i - motion).cos() < -0.5 && (th[j] - motion).cos() < -0.5 {
                return Some((
                    i,
                    format!(
                        "heading θ = {} rad, motion towards {} rad",
                        fmt_num(*th_i),
                        fmt_num(motion)
                    ),
                ));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_csv_plan_reads_its_columns_by_name_in_any_order() {
        let p = Plan::from_csv(
            Path::new("p.csv"),
            "y_m,t_s,x_m\n0,1,0\n0,2,1\n0.1,3,2\n0.2,4,3\n",
        )
        .unwrap();
        assert_eq!(p.t_s, Some(vec![0.0, 1.0, 2.0, 3.0]));
        assert_eq!(p.x_m, vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(p.y_m[3], 0.2);
    }

    #[test]
    fn a_spreadsheets_byte_order_mark_is_not_part_of_the_first_column() {
        let text = "\u{feff}x_m,y_m\r\n0,0\r\n1,0\r\n2,0\r\n3,1\r\n";
        let p = Plan::from_csv(Path::new("p.csv"), text).unwrap();
        assert_eq!(p.x_m, vec![0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn a_bad_csv_plan_names_the_line_and_column() {
        let e = |text: &str| {
            Plan::from_csv(Path::new("p.csv"), text)
                .unwrap_err()
                .to_string()
        };
        assert!(e("x_m,speed\n").contains("unknown column 'speed'"));
        assert!(e("t_s,x_m\n").contains("x_m and y_m"));
        assert!(e("x_m,y_m\n0,0\n1,x\n").contains("line 3, column y_m"));
        let m = e("t_s,x_m,y_m\n0,0,0\n1,1,0\n0.5,2,0\n3,3,0\n");
        assert!(
            m.contains("pose 2 time") && m.contains("must increase"),
            "{m}"
        );
    }

    #[test]
    fn commands_integrate_to_exact_arcs() {
        // 1 m/s at 1 rad/s for π/2 s: a quarter circle of radius 1 from (0, 0) heading +x.
        let n = 101;
        let t: Vec<f64> = (0..n)
            .map(|i| i as f64 * std::f64::consts::FRAC_PI_2 / 100.0)
            .collect();
        let p = Plan::from_twists(Path::new("b.mcap"), &t, &vec![1.0; n], &vec![1.0; n]).unwrap();
        let (x, y) = (p.x_m[n - 1], p.y_m[n - 1]);
        assert!(
            (x - 1.0).abs() < 1e-12 && (y - 1.0).abs() < 1e-12,
            "({x}, {y})"
        );
        let e = Plan::from_twists(Path::new("b.mcap"), &t, &vec![-1.0; n], &vec![0.0; n]);
        assert!(e.unwrap_err().to_string().contains("backwards"));
    }
}
