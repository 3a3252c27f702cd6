<?xml version="1.0"?>
<!-- A ROS-style description package written for cosim's tests (not a copy of a published one). -->
<package format="3">
  <name>gallery_xacro_description</name>
  <version>0.1.0</version>
  <description>cosim's xacro gallery robot: a differential-drive base in the manner of published ROS descriptions</description>
  <maintainer email="cosim@example.invalid">cosim</maintainer>
  <license>MIT</license>
  <exec_depend>xacro</exec_depend>
</package>
