"""The library's structure: no import cycle, no ROS, and a serving format that needs no simulator.
"""

import ast
import subprocess
import sys

from conftest import ROOT

LIBRARY = ROOT / "training" / "lexpol"
ROS_PACKAGES = ("rclpy", "lexpol_msgs", "lexpol_nodes", "std_msgs", "sensor_msgs", "rosbag2_py")


def module_name(path) -> str:
    parts = path.relative_to(LIBRARY.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path) -> set[str]:
    """Every module ``path`` imports, at module level or inside functions."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found |= {f"{node.module}.{alias.name}" for alias in node.names}
    return found


def import_graph() -> dict[str, set[str]]:
    modules = {module_name(p): p for p in LIBRARY.rglob("*.py")}
    return {name: {m for m in imports_of(path) if m in modules and m != name}
            for name, path in modules.items()}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}  # 1: on the current path, 2: finished
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def test_find_cycle_finds_one():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_the_library_has_no_import_cycle():
    graph = import_graph()
    assert len(graph) > 20 and "lexpol.sac" in graph["lexpol.experiment"]  # the graph is real
    assert find_cycle(graph) is None, " -> ".join(find_cycle(graph))


def test_the_library_never_imports_ros():
    offenders = {module_name(p): sorted(m for m in imports_of(p) if m.split(".")[0] in ROS_PACKAGES)
                 for p in LIBRARY.rglob("*.py")}
    assert {m: i for m, i in offenders.items() if i} == {}


def test_the_bundle_format_loads_without_a_simulator():
    code = ("import sys, lexpol.bundle; print(sorted(m for m in ('gymnasium', 'metaworld', "
            "'mujoco', 'lexpol.envs') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True)
    assert out.stdout.strip() == "[]"


def test_the_ros_package_declares_what_its_code_imports():
    """lexpol_nodes' package.xml names every package its code (and launch file) imports, other
    than the standard library and the pip-installed lexpol library."""
    import xml.etree.ElementTree as ET

    package = ROOT / "ros_ws" / "src" / "lexpol_nodes"
    xml = ET.parse(package / "package.xml").getroot()
    declared = {e.text for e in xml if e.tag.endswith("depend")}
    rosdep_keys = {"numpy": "python3-numpy", "yaml": "python3-yaml"}
    files = [*(package / "lexpol_nodes").glob("*.py"), *(package / "launch").glob("*.py")]
    imported = {m.split(".")[0] for f in files for m in imports_of(f)}
    needed = {rosdep_keys.get(m, m) for m in imported
              if m not in sys.stdlib_module_names and m not in ("lexpol", "lexpol_nodes")}
    assert "rclpy" in needed and "launch_ros" in needed  # the scan is real
    assert needed - declared == set()
