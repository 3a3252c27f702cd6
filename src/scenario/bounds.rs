//! Physical bounds on scenario values that the sections' own checks do not cover: the name (it
//! names the default output folder), the payload, the declared slip-onset window (the
//! engine's own bounds are checked by `EngineSettings::validate`). Each bound is stated in the field's doc too.

use super::payload::Payload;
use crate::compare::Expectations;
use crate::error::FieldError;
use crate::units::{fmt_num, within};

/// Longest scenario name, bytes.
pub(super) const MAX_NAME_BYTES: usize = 100;

/// Largest payload, kg (the critical-payload search also stops there).
pub(crate) const MAX_PAYLOAD_KG: f64 = 100.0;

/// Largest |coordinate| of the payload position, m.
pub(super) const MAX_PAYLOAD_OFFSET_M: f64 = 5.0;

/// Friction coefficients cosim accepts (μ and the engine's μ); the top is the one a load-cell
/// pull may give.
pub(super) const MU_RANGE: [f64; 2] = [0.01, crate::friction::MAX_MU];

type Check = Result<(), FieldError>;

/// A scenario name is a plain file name (it names `out/<name>`): 1 to [`MAX_NAME_BYTES`]
/// bytes of letters, digits, `_`, `-`, `.` and `+`, not starting with `.`.
pub(crate) fn check_name(name: &str) -> Result<(), String> {
    let plain = |c: char| c.is_alphanumeric() || "_-.+".contains(c);
    if name.is_empty() {
        Err("must not be empty (it names the output folder out/<name>)".into())
    } else if name.len() > MAX_NAME_BYTES {
        Err(format!(
            "is {} bytes long; at most {MAX_NAME_BYTES} (it names the output folder out/<name>)",
            name.len()
        ))
    } else if name.starts_with('.') {
        Err(format!(
            "{name:?} must not start with '.' (it names the output folder out/<name>)"
        ))
    } else if let Some(c) = name.chars().find(|c| !plain(*c)) {
        Err(format!(
            "{name:?} holds {c:?}: use letters, digits, '_', '-', '.' and '+' only (it names the output folder out/<name>)"
        ))
    } else {
        Ok(())
    }
}

/// `payload.mass_kg` in [0, [`MAX_PAYLOAD_KG`]]; `payload.position_m` within
/// ±[`MAX_PAYLOAD_OFFSET_M`] and above the ground (z > −wheel radius, z measured from the axle).
pub(super) fn payload(p: &Payload, wheel_radius_m: f64) -> Check {
    within("payload.mass_kg", p.mass_kg, 0.0, MAX_PAYLOAD_KG, "kg")?;
    for (axis, v) in ["x", "y", "z"].iter().zip(p.position_m) {
        within(
            "payload.position_m",
            v,
            -MAX_PAYLOAD_OFFSET_M,
            MAX_PAYLOAD_OFFSET_M,
            &format!("m ({axis})"),
        )?;
    }
    let z = p.position_m[2];
    if z <= -wheel_radius_m {
        return Err(FieldError::new(
            "payload.position_m",
            format!(
                "z = {} m puts the payload {} m below the ground (z is measured from the axle, {} m above the ground)",
                fmt_num(z),
                fmt_num(-z - wheel_radius_m),
                fmt_num(wheel_radius_m)
            ),
        ));
    }
    Ok(())
}

/// A friction coefficient within [`MU_RANGE`].
pub(super) fn mu(field: &str, v: f64) -> Check {
    within(field, v, MU_RANGE[0], MU_RANGE[1], "")
}

/// `engine_slip_onset_window_s = [from, to]` with 0 ≤ from ≤ to, both finite.
pub(super) fn expect(x: &Expectations) -> Check {
    let Some([a, b]) = x.engine_slip_onset_window_s else {
        return Ok(());
    };
    let field = "engine_slip_onset_window_s";
    if !(a.is_finite() && b.is_finite() && a >= 0.0 && b >= 0.0) {
        return Err(FieldError::new(
            field,
            format!(
                "[{}, {}]: both ends must be finite times >= 0 s",
                fmt_num(a),
                fmt_num(b)
            ),
        ));
    }
    if a > b {
        return Err(FieldError::new(
            field,
            format!(
                "[{}, {}]: the window must start before it ends",
                fmt_num(a),
                fmt_num(b)
            ),
        ));
    }
    Ok(())
}
