# A ros2_control diff_drive_controller parameter file for urdf/gallery/heavy_rear_com.urdf
# (the MiR250-like gallery robot), written for cosim as a robot's bringup package would ship it.
# `[drive] controller = "controllers/heavy_diff_drive.yaml"` in a scenario reads it: the
# linear.x limits bound the profile, angular.z.max_velocity the friction-limited profile's yaw
# rate, and the wheel geometry is checked against the URDF.
diff_drive_controller:
  ros__parameters:
    left_wheel_names: ["left_wheel_joint"]
    right_wheel_names: ["right_wheel_joint"]
    wheel_separation: 0.4452
    wheel_radius: 0.0625
    wheel_separation_multiplier: 1.0
    left_wheel_radius_multiplier: 1.0
    right_wheel_radius_multiplier: 1.0
    publish_rate: 50.0
    odom_frame_id: odom
    base_frame_id: base_footprint
    open_loop: false
    enable_odom_tf: true
    cmd_vel_timeout: 0.5
    linear.x.max_velocity: 0.6
    linear.x.min_velocity: -0.6
    linear.x.max_acceleration: 0.4
    linear.x.max_jerk: .nan
    angular.z.max_velocity: 0.8
    angular.z.min_velocity: -0.8
    angular.z.max_acceleration: 1.5
