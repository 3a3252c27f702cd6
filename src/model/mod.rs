//! The robot as cosim understands it: plain data derived from one URDF.
//!
//! [`urdf`] is the only user of `urdf-rs`; everything else reads [`Robot`]. The robot frame `P`
//! has its origin at the midpoint of the driving-wheel axle, at axle height; x forward, y left,
//! z up. The ground is the plane `z = -wheel_radius_m`.

mod limits;
mod mass;
mod mesh;
mod motor;
mod plausibility;
mod robot;
mod support;
mod urdf;

pub(crate) use limits::check_com_height;
pub use mass::RigidPart;
#[cfg(feature = "record")]
pub(crate) use mesh::drawable_bytes;
pub use motor::{Motor, MotorExcess};
pub use plausibility::{
    ChassisGyration, MASSIVE_LINK_FRACTION, MIN_CHASSIS_GYRATION_RATIO, MIN_WHEEL_GYRATION_RATIO,
    MassWithoutGeometry, Plausibility, WheelGyration,
};
pub use robot::{
    Body, Caster, DdmrParams, GRAVITY_MPS2, JointNames, MIN_STAND_IN_SCALE,
    MIN_SUPPORT_LOAD_FRACTION, Robot, Shape, TriMesh, VisualShape, WHEEL_NAMES, Wheel,
};
pub use support::{CasterContacts, MAX_CASTERS, MAX_SUPPORTS, SupportSplit, split_loads};
pub use urdf::{EXPANDED_URDF, Sources, load_robot, load_robot_from, load_robot_with};
