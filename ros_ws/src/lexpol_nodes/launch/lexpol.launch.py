"""ros2 launch lexpol_nodes lexpol.launch.py bundle:=/path/to/bundle (full ROS installs)."""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    bundle = LaunchConfiguration("bundle")
    task = LaunchConfiguration("task")
    return LaunchDescription([
        DeclareLaunchArgument("bundle", description="policy bundle directory"),
        DeclareLaunchArgument("task", default_value="reach-v3", description="initial scene"),
        Node(package="lexpol_nodes", executable="context_node", name="context"),
        Node(package="lexpol_nodes", executable="gating_policy_node", name="gating_policy",
             parameters=[{"bundle": bundle}]),
        Node(package="lexpol_nodes", executable="simulator_node", name="simulator",
             parameters=[{"task": task}]),
    ])
