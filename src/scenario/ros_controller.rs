//! `[drive] controller`: a ros2_control `diff_drive_controller` parameter file (YAML). Read:
//! the wheel separation and radius with their multipliers (checked against the URDF) and the
//! `linear.x` / `angular.z` limits (`max_velocity`, `max_acceleration`, `max_jerk`), which bound
//! the scenario's profile.
//!
//! The file is read by a small reader of the YAML a ROS 2 parameter file uses: nested maps by
//! indentation, `key: value` scalars, comments, flow lists (kept as text), and keys that are
//! themselves dotted (`linear.x.max_velocity: 1.0`) or nested (`linear: {x: …}` as blocks).
//! Anchors, multi-line scalars and block lists are refused with their line.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use crate::trajectory::TrajectorySpec;

/// The `diff_drive_controller` parameters cosim uses (`None`: not in the file, `.nan`, or its
/// `has_*_limits` is false).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct DiffDriveParams {
    /// `wheel_separation` × `wheel_separation_multiplier`, m.
    pub wheel_separation_m: Option<f64>,
    /// `wheel_radius` × each wheel's `*_wheel_radius_multiplier` (left, right), m.
    pub wheel_radius_m: [Option<f64>; 2],
    /// `linear.x.max_velocity`, m/s.
    pub max_velocity_mps: Option<f64>,
    /// `linear.x.max_acceleration`, m/s².
    pub max_acceleration_mps2: Option<f64>,
    /// `linear.x.max_jerk`, m/s³.
    pub max_jerk_mps3: Option<f64>,
    /// `angular.z.max_velocity`, rad/s.
    pub max_yaw_rate_radps: Option<f64>,
    /// `angular.z.max_acceleration`, rad/s² (read and stated; not applied).
    pub max_yaw_accel_radps2: Option<f64>,
}

/// The YAML text's scalars by their full dotted key (`node.ros__parameters.wheel_radius`).
fn flatten(text: &str) -> Result<BTreeMap<String, String>, String> {
    let mut out = BTreeMap::new();
    // (indent, key) of the open maps.
    let mut stack: Vec<(usize, String)> = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line_no = k + 1;
        let line = strip_comment(raw);
        if line.trim().is_empty() || line.trim() == "---" {
            continue;
        }
        let indent = line.len() - line.trim_start().len();
        let body = line.trim();
        if body.starts_with("- ") || body == "-" || body.starts_with('&') || body.starts_with('*') {
            return Err(format!(
                "line {line_no}: a block list or an anchor ({body:?}); cosim reads maps of scalars and flow lists"
            ));
        }
        let Some((key, value)) = body.split_once(':') else {
            return Err(format!(
                "line {line_no}: expected `key: value`, got {body:?}"
            ));
        };
        let key = key
            .trim()
            .trim_matches(|c| c == '"' || c == '\'')
            .to_string();
        let value = value.trim();
        while stack.last().is_some_and(|(i, _)| *i >= indent) {
            stack.pop();
        }
        if value.is_empty() {
            stack.push((indent, key));
            continue;
        }
        if value.starts_with('|') || value.starts_with('>') || value.starts_with('&') {
            return Err(format!(
                "line {line_no}: a multi-line scalar or an anchor for {key:?}"
            ));
        }
        let full = stack
            .iter()
            .map(|(_, k)| k.as_str())
            .chain([key.as_str()])
            .collect::<Vec<_>>()
            .join(".");
        out.insert(
            full,
            value.trim_matches(|c| c == '"' || c == '\'').to_string(),
        );
    }
    Ok(out)
}

/// `line` without a `#` comment (one outside quotes, at the start or after a space).
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    let mut prev = ' ';
    for (i, c) in line.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '"' || c == '\'' => quote = Some(c),
            None if c == '#' && prev.is_whitespace() => return &line[..i],
            None => {}
        }
        prev = c;
    }
    line
}

/// The value of the parameter `name` (the part after `ros__parameters.`, or the whole key in a
/// file without that level).
fn param<'a>(map: &'a BTreeMap<String, String>, name: &str) -> Option<(&'a str, &'a str)> {
    map.iter()
        .find(|(k, _)| {
            k.as_str() == name
                || k.ends_with(&format!("ros__parameters.{name}"))
                || k.ends_with(&format!(".{name}")) && !k.contains("ros__parameters")
        })
        .map(|(k, v)| (k.as_str(), v.as_str()))
}

/// A number, `.nan` (no limit) as `None`; anything else an error naming the key.
fn number(key: &str, v: &str) -> Result<Option<f64>, String> {
    let lower = v.to_ascii_lowercase();
    if lower == ".nan" || lower == "nan" {
        return Ok(None);
    }
    let x: f64 = v
        .parse()
        .map_err(|_| format!("{key}: expected a number, got {v:?}"))?;
    if !(x.is_finite() && x > 0.0) {
        return Err(format!("{key}: must be a finite number > 0, got {v}"));
    }
    Ok(Some(x))
}

impl DiffDriveParams {
    /// Reads `text` (the file `path`, for messages); the error names the line or the key.
    pub fn parse(text: &str) -> Result<DiffDriveParams, String> {
        let map = flatten(text)?;
        let get = |name: &str| -> Result<Option<f64>, String> {
            match param(&map, name) {
                Some((k, v)) => number(k, v),
                None => Ok(None),
            }
        };
        let switched_off =
            |name: &str| param(&map, name).is_some_and(|(_, v)| v.eq_ignore_ascii_case("false"));
        let limit = |axis: &str, what: &str, has: &str| -> Result<Option<f64>, String> {
            if switched_off(&format!("{axis}.has_{has}_limits")) {
                return Ok(None);
            }
            get(&format!("{axis}.max_{what}"))
        };
        let multiplier = |name: &str| -> Result<f64, String> { Ok(get(name)?.unwrap_or(1.0)) };
        let separation = get("wheel_separation")?;
        let radius = get("wheel_radius")?;
        let p = DiffDriveParams {
            wheel_separation_m: match separation {
                Some(s) => Some(s * multiplier("wheel_separation_multiplier")?),
                None => None,
            },
            wheel_radius_m: [
                match radius {
                    Some(r) => Some(r * multiplier("left_wheel_radius_multiplier")?),
                    None => None,
                },
                match radius {
                    Some(r) => Some(r * multiplier("right_wheel_radius_multiplier")?),
                    None => None,
                },
            ],
            max_velocity_mps: limit("linear.x", "velocity", "velocity")?,
            max_acceleration_mps2: limit("linear.x", "acceleration", "acceleration")?,
            max_jerk_mps3: limit("linear.x", "jerk", "jerk")?,
            max_yaw_rate_radps: limit("angular.z", "velocity", "velocity")?,
            max_yaw_accel_radps2: limit("angular.z", "acceleration", "acceleration")?,
        };
        Ok(p)
    }

    /// What differs from the URDF's `track_m` and wheel radii `radius_m` (left, right) by more
    /// than 1 %, in words naming `file`.
    pub fn mismatches(&self, file: &Path, track_m: f64, radius_m: [f64; 2]) -> Vec<String> {
        let mut out = Vec::new();
        let off = |a: f64, b: f64| (a / b - 1.0).abs() > 0.01;
        if let Some(s) = self.wheel_separation_m
            && off(s, track_m)
        {
            out.push(format!(
                "{}: wheel_separation × multiplier = {s:.4} m, but the URDF's wheels are {track_m:.4} m apart ({:+.1} %)",
                file.display(),
                100.0 * (s / track_m - 1.0)
            ));
        }
        for (w, name) in ["left", "right"].iter().enumerate() {
            if let Some(r) = self.wheel_radius_m[w]
                && off(r, radius_m[w])
            {
                out.push(format!(
                    "{}: wheel_radius × {name}_wheel_radius_multiplier = {r:.4} m, but the URDF's {name} wheel has r = {:.4} m ({:+.1} %)",
                    file.display(),
                    radius_m[w],
                    100.0 * (r / radius_m[w] - 1.0)
                ));
            }
        }
        out
    }
}

/// Bounds `t` by the controller's limits `c` (read from `file`); what changed, in words
/// (`plan_is_timed`: `t`'s plan keeps its own timing unless the profile is friction-limited).
pub(super) fn bound_by_controller(
    c: &DiffDriveParams,
    file: &Path,
    t: &mut TrajectorySpec,
    plan_is_timed: bool,
) -> Vec<String> {
    use crate::trajectory::ProfileKind;
    let name = file.display();
    let mut notes = Vec::new();
    let mut lower = |what: &str, field: &str, value: &mut f64, limit: Option<f64>, unit: &str| {
        if let Some(l) = limit
            && *value > l
        {
            let was = if value.is_finite() {
                value.to_string()
            } else {
                "none".to_string()
            };
            notes.push(format!(
                "{name}: {what} {l} {unit} bounds trajectory.{field} ({was} -> {l})"
            ));
            *value = l;
        }
    };
    lower(
        "linear.x.max_acceleration",
        "accel_limit_mps2",
        &mut t.accel_limit_mps2,
        c.max_acceleration_mps2,
        "m/s²",
    );
    if t.profile == ProfileKind::FrictionLimited {
        let mut cap = t.max_speed_mps.unwrap_or(f64::INFINITY);
        lower(
            "linear.x.max_velocity",
            "max_speed_mps",
            &mut cap,
            c.max_velocity_mps,
            "m/s",
        );
        t.max_speed_mps = cap.is_finite().then_some(cap);
        let mut yaw = t.max_yaw_rate_radps.unwrap_or(f64::INFINITY);
        lower(
            "angular.z.max_velocity",
            "max_yaw_rate_radps",
            &mut yaw,
            c.max_yaw_rate_radps,
            "rad/s",
        );
        t.max_yaw_rate_radps = yaw.is_finite().then_some(yaw);
    } else {
        lower(
            "linear.x.max_velocity",
            "cruise_speed_mps",
            &mut t.cruise_speed_mps,
            c.max_velocity_mps,
            "m/s",
        );
        if let Some(j) = c.max_jerk_mps3 {
            let mut jerk = t.jerk_limit_mps3.unwrap_or(f64::INFINITY);
            lower(
                "linear.x.max_jerk",
                "jerk_limit_mps3",
                &mut jerk,
                Some(j),
                "m/s³",
            );
            t.jerk_limit_mps3 = jerk.is_finite().then_some(jerk);
        }
        if c.max_yaw_rate_radps.is_some() {
            notes.push(format!(
                "{name}: angular.z.max_velocity bounds only a friction_limited profile (this one is {:?})",
                t.profile
            ));
        }
    }
    if t.profile != ProfileKind::FrictionLimited && plan_is_timed {
        notes.push(format!(
            "{name}: the plan keeps its own timing, which these limits do not change (profile = \"friction_limited\" times it within them)"
        ));
    }
    if t.profile == ProfileKind::FrictionLimited && c.max_jerk_mps3.is_some() {
        notes.push(format!(
            "{name}: linear.x.max_jerk is not applied to a friction_limited profile"
        ));
    }
    if c.max_yaw_accel_radps2.is_some() {
        notes.push(format!(
            "{name}: angular.z.max_acceleration is read but not applied"
        ));
    }
    notes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dotted_and_nested_keys_read_alike_and_nan_is_no_limit() {
        let dotted = "diff_drive_controller:\n  ros__parameters:\n    left_wheel_names: [\"left_wheel_joint\"]  # a list\n    wheel_separation: 0.40\n    wheel_separation_multiplier: 1.1\n    wheel_radius: 0.05\n    right_wheel_radius_multiplier: 1.02\n    linear.x.max_velocity: 0.8\n    linear.x.max_acceleration: 0.4\n    linear.x.max_jerk: .nan\n    angular.z.max_velocity: 1.5\n";
        let p = DiffDriveParams::parse(dotted).unwrap();
        assert!((p.wheel_separation_m.unwrap() - 0.44).abs() < 1e-12);
        assert_eq!(p.wheel_radius_m[0], Some(0.05));
        assert!((p.wheel_radius_m[1].unwrap() - 0.051).abs() < 1e-12);
        assert_eq!(
            (p.max_velocity_mps, p.max_acceleration_mps2, p.max_jerk_mps3),
            (Some(0.8), Some(0.4), None)
        );
        assert_eq!(p.max_yaw_rate_radps, Some(1.5));
        let nested = "diff_drive_controller:\n  ros__parameters:\n    wheel_separation: 0.40\n    linear:\n      x:\n        has_velocity_limits: true\n        max_velocity: 0.8\n        has_acceleration_limits: false\n        max_acceleration: 0.4\n";
        let q = DiffDriveParams::parse(nested).unwrap();
        assert_eq!(
            (q.max_velocity_mps, q.max_acceleration_mps2),
            (Some(0.8), None)
        );
        let m = p.mismatches(Path::new("dd.yaml"), 0.40, [0.05, 0.05]);
        assert_eq!(m.len(), 2, "{m:?}");
        assert!(
            m[0].contains("wheel_separation") && m[0].contains("+10.0 %"),
            "{m:?}"
        );
        assert!(
            DiffDriveParams::parse("a:\n  - 1\n")
                .unwrap_err()
                .contains("line 2")
        );
        assert!(
            DiffDriveParams::parse("n:\n  ros__parameters:\n    wheel_radius: -1\n")
                .unwrap_err()
                .contains("wheel_radius")
        );
    }
}
