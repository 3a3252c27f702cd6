#!/usr/bin/env python3
# Cross-checks src/bag against the reference Python MCAP libraries (not run by CI or tests).
#
#   python3 -m venv /tmp/bag-venv && /tmp/bag-venv/bin/pip install mcap mcap-ros2-support
#   COSIM_BAG_OUT=/tmp/cosim.mcap cargo test --test it bag::write_a_bag_for_an_outside_decoder
#   /tmp/bag-venv/bin/python scripts/bag_crosscheck.py decode /tmp/cosim.mcap   # cosim's bag, in Python
#   /tmp/bag-venv/bin/python scripts/bag_crosscheck.py write out.mcap           # src/bag/testdata/mcap_ros2_python.mcap
#
# The bag `write` makes is the fixture tests/it/bag.rs reads (a path and Twists, zstd chunks).
import math, sys
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from mcap_ros2.writer import Writer as Ros2Writer

def decode(path):
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        print(path, "profile:", reader.get_header().profile)
        for schema, channel, message, ros_msg in reader.iter_decoded_messages():
            if schema.name == "nav_msgs/msg/Path":
                print(" ", channel.topic, schema.name, "frame", ros_msg.header.frame_id,
                      "poses", [(p.header.stamp.sec, p.header.stamp.nanosec, p.pose.position.x,
                                 p.pose.position.y, round(2*math.atan2(p.pose.orientation.z, p.pose.orientation.w), 12))
                                for p in ros_msg.poses])
            elif schema.name == "geometry_msgs/msg/TwistStamped":
                print(" ", channel.topic, schema.name, message.log_time, ros_msg.header.stamp.sec,
                      ros_msg.header.stamp.nanosec, ros_msg.twist.linear.x, ros_msg.twist.angular.z)
            else:
                print(" ", channel.topic, schema.name, message.log_time, ros_msg.linear.x, ros_msg.angular.z)

RULE = "=" * 80
PATH_DEF = f"""std_msgs/Header header
geometry_msgs/PoseStamped[] poses
{RULE}
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
{RULE}
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
{RULE}
MSG: geometry_msgs/PoseStamped
std_msgs/Header header
Pose pose
{RULE}
MSG: geometry_msgs/Pose
Point position
Quaternion orientation
{RULE}
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z
{RULE}
MSG: geometry_msgs/Quaternion
float64 x 0
float64 y 0
float64 z 0
float64 w 1
"""
TWIST_DEF = f"""Vector3 linear
Vector3 angular
{RULE}
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
"""

def write(path):
    # Definitions as rosbag2 stores them (here from cosim's own text files, passed in).
    with open(path, "wb") as f:
        w = Ros2Writer(f)  # zstd chunks by default
        ps = w.register_msgdef("nav_msgs/msg/Path", PATH_DEF)
        ts = w.register_msgdef("geometry_msgs/msg/Twist", TWIST_DEF)
        poses = []
        for i in range(4):
            th = 0.4 * i - 0.5
            poses.append({"header": {"stamp": {"sec": 1_700_000_100, "nanosec": 250_000_000 * i}, "frame_id": "map"},
                          "pose": {"position": {"x": 0.5 * i, "y": -0.25 * i, "z": 0.0},
                                   "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(th / 2), "w": math.cos(th / 2)}}})
        w.write_message("/plan", ps, {"header": {"stamp": {"sec": 1_700_000_100, "nanosec": 0}, "frame_id": "map"},
                                      "poses": poses}, log_time=1_700_000_100_000_000_000)
        for i in range(3):
            t = 1_700_000_100_000_000_000 + 100_000_000 * i
            w.write_message("/cmd_vel", ts, {"linear": {"x": 0.1 * i, "y": 0.0, "z": 0.0},
                                             "angular": {"x": 0.0, "y": 0.0, "z": -0.2 * i}},
                            log_time=t, publish_time=t)
        w.finish()

if sys.argv[1] == "decode":
    decode(sys.argv[2])
else:
    write(sys.argv[2])
