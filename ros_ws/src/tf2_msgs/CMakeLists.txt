# Vendored from ros2/geometry2 (branch jazzy, 646342c6, tf2_msgs 0.36.4): tf2_msgs has no PyPI
# wheel. The interface files are unchanged, so the type names and hashes are ROS's own; only the
# linter tests and the ros1_bridge mapping rule are left out.
cmake_minimum_required(VERSION 3.5)
project(tf2_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TF2Error.msg"
  "msg/TFMessage.msg"
  "srv/FrameGraph.srv"
  "action/LookupTransform.action"
  DEPENDENCIES builtin_interfaces geometry_msgs
)

ament_package()
