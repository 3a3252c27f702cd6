//! Entity paths of the recording, in one place.

use crate::dynamics::DynSample;
use crate::engine::EngineStep;
use crate::trajectory::Sample;

/// The 3D entity paths.
#[derive(Debug, Clone, Copy)]
pub struct EntityPaths {
    /// Ground grid.
    pub ground: &'static str,
    /// The reference path.
    pub reference_path: &'static str,
    /// The engine's track of the axle midpoint.
    pub engine_track: &'static str,
    /// Waypoints, knots, inflexions and curvature extrema.
    pub features: &'static str,
    /// The robot at its engine pose.
    pub robot: &'static str,
    /// The robot's deck at the reference pose.
    pub ghost: &'static str,
    /// Wheel contact-force arrows.
    pub contact_forces: &'static str,
    /// Where slip happened.
    pub slip_markers: &'static str,
}

impl Default for EntityPaths {
    fn default() -> Self {
        EntityPaths {
            ground: "world/ground",
            reference_path: "world/reference_path",
            engine_track: "world/engine_track",
            features: "world/features",
            robot: "world/robot",
            ghost: "world/ghost",
            contact_forces: "world/contact_forces",
            slip_markers: "world/slip_markers",
        }
    }
}

/// One time series of the recording.
pub struct SeriesSpec {
    /// Entity path.
    pub path: &'static str,
    /// Legend name.
    pub name: &'static str,
    /// Value at one sample.
    pub value: fn(&Sample, &DynSample, &EngineStep) -> f64,
}

/// Every time series, analytic and engine side by side.
pub const PLOTS: &[SeriesSpec] = &[
    SeriesSpec {
        path: "plots/speed/reference",
        name: "V reference",
        value: |r, _, _| r.v_mps,
    },
    SeriesSpec {
        path: "plots/speed/engine",
        name: "V engine",
        value: |_, _, e| e.v_mps,
    },
    SeriesSpec {
        path: "plots/yaw_rate/reference",
        name: "Omega reference",
        value: |r, _, _| r.omega_radps,
    },
    SeriesSpec {
        path: "plots/yaw_rate/engine",
        name: "Omega engine",
        value: |_, _, e| e.omega_radps,
    },
    SeriesSpec {
        path: "plots/yaw_accel/reference",
        name: "Omega dot reference",
        value: |r, _, _| r.omega_dot_radps2,
    },
    SeriesSpec {
        path: "plots/torque/tau1_analytic",
        name: "tau1 analytic",
        value: |_, d, _| d.tau_nm[0],
    },
    SeriesSpec {
        path: "plots/torque/tau2_analytic",
        name: "tau2 analytic",
        value: |_, d, _| d.tau_nm[1],
    },
    SeriesSpec {
        path: "plots/torque/tau1_engine",
        name: "tau1 engine",
        value: |_, _, e| e.tau_applied_nm[0],
    },
    SeriesSpec {
        path: "plots/torque/tau2_engine",
        name: "tau2 engine",
        value: |_, _, e| e.tau_applied_nm[1],
    },
    SeriesSpec {
        path: "plots/normal_load/n1_analytic",
        name: "N1 analytic",
        value: |_, d, _| d.normal_n[0],
    },
    SeriesSpec {
        path: "plots/normal_load/n2_analytic",
        name: "N2 analytic",
        value: |_, d, _| d.normal_n[1],
    },
    SeriesSpec {
        path: "plots/normal_load/caster_analytic",
        name: "N caster analytic",
        value: |_, d, _| d.normal_n[2],
    },
    SeriesSpec {
        path: "plots/normal_load/n1_engine",
        name: "N1 engine",
        value: |_, _, e| e.normal_n[0],
    },
    SeriesSpec {
        path: "plots/normal_load/n2_engine",
        name: "N2 engine",
        value: |_, _, e| e.normal_n[1],
    },
    SeriesSpec {
        path: "plots/normal_load/caster_engine",
        name: "N caster engine",
        value: |_, _, e| e.normal_n[2],
    },
    SeriesSpec {
        path: "plots/eta/eta1_predicted",
        name: "eta1 predicted",
        value: |_, d, _| d.eta[0],
    },
    SeriesSpec {
        path: "plots/eta/eta2_predicted",
        name: "eta2 predicted",
        value: |_, d, _| d.eta[1],
    },
    SeriesSpec {
        path: "plots/eta/eta1_engine",
        name: "eta1 engine",
        value: |_, _, e| e.eta[0],
    },
    SeriesSpec {
        path: "plots/eta/eta2_engine",
        name: "eta2 engine",
        value: |_, _, e| e.eta[1],
    },
    SeriesSpec {
        path: "plots/slip_speed/left",
        name: "slip speed left",
        value: |_, _, e| e.slip_speed_mps[0],
    },
    SeriesSpec {
        path: "plots/slip_speed/right",
        name: "slip speed right",
        value: |_, _, e| e.slip_speed_mps[1],
    },
];
