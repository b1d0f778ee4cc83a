"""Declaring node parameters with descriptors: a description, a range, read-only where a change
would need a restart. ``ros2 param describe`` shows them; out-of-range values are refused by
rclpy, at start-up (the node exits naming the parameter) and on a live set."""

from __future__ import annotations

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterValueException
from rclpy.node import Node

FLOAT_MAX = 1e9


def declare(node: Node, name: str, default, description: str, *,
            minimum: float | None = None, maximum: float | None = None,
            choices: tuple[str, ...] | None = None, read_only: bool = False):
    """Declare ``name`` with its descriptor; the value in force.

    :param minimum: smallest value accepted (numbers); a float range excludes nothing below it.
    :param choices: the accepted strings (named in the description and checked here).
    """
    text = description + (f" (one of: {', '.join(choices)})" if choices else "")
    desc = ParameterDescriptor(description=text, read_only=read_only)
    if minimum is not None or maximum is not None:
        if isinstance(default, float):
            desc.floating_point_range = [FloatingPointRange(
                from_value=float(minimum if minimum is not None else -FLOAT_MAX),
                to_value=float(maximum if maximum is not None else FLOAT_MAX))]
        elif isinstance(default, int) and not isinstance(default, bool):
            desc.integer_range = [IntegerRange(
                from_value=int(minimum if minimum is not None else -(2**31)),
                to_value=int(maximum if maximum is not None else 2**31 - 1), step=1)]
    try:
        value = node.declare_parameter(name, default, desc).value
    except InvalidParameterValueException as e:
        raise SystemExit(f"{name} must be within [{minimum}, {maximum}] ({e})") from None
    if choices and value not in choices:
        raise SystemExit(f"parameter {name} must be one of {list(choices)}, not {value!r}")
    return value
