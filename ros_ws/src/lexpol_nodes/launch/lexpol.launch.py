"""``ros2 launch lexpol_nodes lexpol.launch.py [bundle:=DIR] [task:=reach-v3] [record:=DIR]
[split:=episode] [namespace:=NS] [params_file:=FILE.yaml] [realtime_priority:=N]
[context_nice:=N]`` (full ROS
installs): the graph that
``lexpol up`` starts, from the same :func:`lexpol_nodes.graph.node_parameters`, with the same
namespace remaps and respawn."""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch_ros.actions import Node
from lexpol_nodes.graph import (
    RESPAWN_BACKOFF_S,
    default_bundle,
    namespace_remaps,
    node_environment,
    node_parameters,
)

ARGUMENTS = {
    "bundle": (default_bundle(), "policy bundle directory or committed bundle name"),
    "task": ("reach-v3", "initial scene"),
    "record": ("", "also run the recorder, writing bags to this directory"),
    "split": ("session", "with record: session (one file) or episode"),
    "namespace": ("", "put every node and topic under /NAMESPACE"),
    "params_file": ("", "a ROS parameters file; its values win"),
    "realtime_priority": ("", "SCHED_FIFO priority 1-99 of the simulator and the gate (empty or "
                              "0: the normal scheduler)"),
    "context_nice": ("10", "nice value 0-19 of the context node once it is ready (0: the loop's "
                           "own)"),
}


def launch_nodes(context):
    arg = {name: context.launch_configurations[name] for name in ARGUMENTS}
    record = {"output_dir": arg["record"], "split": arg["split"]} if arg["record"] else None
    nodes = []
    for module, params in node_parameters(arg["bundle"], arg["task"], record=record).items():
        nodes.append(Node(package="lexpol_nodes", executable=module,
                          namespace=arg["namespace"].strip("/") or None,
                          parameters=[params] + ([arg["params_file"]] if arg["params_file"]
                                                 else []),
                          remappings=namespace_remaps(arg["namespace"]),
                          respawn=True, respawn_delay=RESPAWN_BACKOFF_S[0], output="screen",
                          additional_env=node_environment(module, arg["realtime_priority"] or 0,
                                                          arg["context_nice"] or 0)))
    return nodes


def generate_launch_description():
    return LaunchDescription(
        [DeclareLaunchArgument(name, default_value=default, description=doc)
         for name, (default, doc) in ARGUMENTS.items()] + [OpaqueFunction(function=launch_nodes)])
