<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lapsurgie_msgs</name>
  <version>0.1.0</version>
  <description>
    The messages LapSurgie Console publishes and reads besides the standard
    ones (console state, robot bridge state and requests, the
    simulated task's events, and the loop telemetry, master inputs, journal
    and video frames of the console's recordings), so that ROS 2
    tools (ros2 topic echo, ros2 bag, PlotJuggler) decode them.
  </description>
  <maintainer email="dev@lapsurgie">LapSurgie</maintainer>
  <license>Proprietary</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
