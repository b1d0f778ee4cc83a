from glob import glob

from setuptools import find_packages, setup

package_name = "lexpol_nodes"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package_name}"]),
        (f"share/{package_name}", ["package.xml"]),
        (f"share/{package_name}/launch", glob("launch/*.launch.py")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="lexpol maintainers",
    maintainer_email="maintainers@lexpol.dev",
    description="Thin ROS 2 nodes over the lexpol library",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "simulator_node = lexpol_nodes.simulator_node:main",
            "context_node = lexpol_nodes.context_node:main",
            "gating_policy_node = lexpol_nodes.gating_policy_node:main",
            "recorder_node = lexpol_nodes.recorder_node:main",
            "external_policy_node = lexpol_nodes.external_policy_node:main",
        ],
        # the ROS subcommands of `lexpol` (up, task, topic, replay, demo): see lexpol.cli
        "lexpol.commands": ["ros = lexpol_nodes.commands:add_subcommands"],
    },
)
