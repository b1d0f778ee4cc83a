<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lexpol_nodes</name>
  <version>0.1.0</version>
  <description>Thin ROS 2 nodes over the lexpol library: MetaWorld simulator, language context, gating policy.</description>
  <maintainer email="maintainers@lexpol.dev">lexpol maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- The lexpol library (training/, with torch, mujoco, metaworld, transformers, mcap) is a pip
       package with no rosdep key: `make setup` installs it into the venv the nodes run in. -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>lexpol_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- launch/lexpol.launch.py -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
