//! Shared helpers.

use std::path::{Path, PathBuf};
use std::process::Output;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn urdf() -> PathBuf {
    root().join("urdf/ddmr.urdf")
}

pub fn cosim(args: &[&str], cwd: &Path) -> Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the cosim binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh scratch folder under target/.
pub fn scratch(name: &str) -> PathBuf {
    let d = root().join("target/test-scratch").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch folder");
    d
}

#[track_caller]
pub fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: got {actual}, expected {expected} within {tol} (off by {:e})",
        (actual - expected).abs()
    );
}

/// A reference sample with the given V, V̇, Ω, Ω̇ (everything else zero).
pub fn sample(v: f64, vd: f64, w: f64, wd: f64) -> cosim::trajectory::Sample {
    cosim::trajectory::Sample {
        t_s: 0.0,
        s_m: 0.0,
        x_m: 0.0,
        y_m: 0.0,
        theta_rad: 0.0,
        kappa_1pm: 0.0,
        dkappa_ds_1pm2: 0.0,
        v_mps: v,
        v_dot_mps2: vd,
        omega_radps: w,
        omega_dot_radps2: wd,
    }
}

/// Writes `text` to `dir/name`.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A path as the `&str` a command line takes.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Exit 2, no panic, and `needles` all in stderr; no number longer than 30 digits in it.
#[track_caller]
pub fn refused(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    for n in needles {
        assert!(err.contains(n), "message does not name {n:?}: {err}");
    }
    let longest_digits = err
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    assert!(
        longest_digits < 30,
        "a {longest_digits}-digit number: {err}"
    );
}

/// A short straight scenario named `t` (0.6 m at 0.3 m/s: a few seconds of simulation) with
/// `extra` TOML lines after its `[trajectory]`.
pub fn tiny_text(extra: &str) -> String {
    format!(
        "name = \"t\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]\ncruise_speed_mps = 0.3\naccel_limit_mps2 = 0.5\n{extra}",
        urdf().to_str().unwrap()
    )
}

/// Runs cosim with a time limit (a hang fails the test instead of blocking it).
pub fn cosim_within(args: &[&str], cwd: &Path, limit_s: u64) -> Output {
    use std::time::{Duration, Instant};
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(args)
        .current_dir(cwd)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let clock = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if clock.elapsed() > Duration::from_secs(limit_s) {
            let _ = child.kill();
            panic!("cosim {args:?} did not finish within {limit_s} s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// A short straight scenario (0.6 m at 0.3 m/s: a few seconds of simulation) with `extra`
/// TOML lines appended to `[trajectory]` and `tail` after it.
pub fn tiny_scenario(name: &str, extra: &str, tail: &str) -> String {
    format!(
        "name = \"{name}\"\n[robot]\nurdf = {:?}\n[friction]\nmu = 0.355\n[trajectory]\npoints_m = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0], [0.6, 0.0]]\ncruise_speed_mps = 0.3\naccel_limit_mps2 = 0.5\n{extra}\n{tail}",
        urdf().to_str().unwrap()
    )
}

/// Names in `dir` that look like cosim temporaries.
pub fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("partial") || n.contains(".cosim-old"))
        .collect()
}

/// `scenarios/paper.toml` at a constant 20 m/s (its paths absolute): the model's demand lifts a
/// wheel before any slip.
pub fn paper_at_20_mps() -> String {
    std::fs::read_to_string(root().join("scenarios/paper.toml"))
        .unwrap()
        .replace("\"../", &format!("\"{}/", root().display()))
        .replace(
            "cruise_speed_mps = 0.2",
            "cruise_speed_mps = 20\nprofile = \"paper_constant\"",
        )
}

pub fn gallery(name: &str) -> PathBuf {
    root().join("urdf/gallery").join(name)
}

pub fn load_gallery(name: &str) -> cosim::model::Robot {
    cosim::model::load_robot(&gallery(name), &cosim::model::JointNames::default())
        .unwrap_or_else(|e| panic!("{name}: {e:#}"))
}

/// `cosim` with `ROS_PACKAGE_PATH` set to `ros_package_path` (or removed).
pub fn cosim_env(args: &[&str], ros_package_path: Option<&Path>) -> Output {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"));
    cmd.args(args).current_dir(root());
    match ros_package_path {
        Some(p) => cmd.env("ROS_PACKAGE_PATH", p),
        None => cmd.env_remove("ROS_PACKAGE_PATH"),
    };
    cmd.output().expect("the cosim binary runs")
}

#[track_caller]
pub fn assert_input_error_naming(o: &Output, file: &str, element: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(err.contains(file), "does not name the file {file}: {err}");
    assert!(err.contains(element), "does not name {element:?}: {err}");
}
