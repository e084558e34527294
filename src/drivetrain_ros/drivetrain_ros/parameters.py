"""Parameter declaration with descriptors (description, range, read-only), the same way in every node."""
from __future__ import annotations

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node


def declare(node: Node, name: str, default, description: str, *, low=None, high=None, read_only=False,
            constraints: str = ""):
    """Declare ``name`` with a descriptor; rclpy itself then refuses values outside [low, high].

    Returns the value in force (the default or a --ros-args override).
    """
    descriptor = ParameterDescriptor(name=name, description=description, read_only=read_only,
                                     additional_constraints=constraints)
    if low is not None or high is not None:
        if isinstance(default, bool):
            raise TypeError("a boolean parameter has no range")
        if isinstance(default, int):
            descriptor.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=1)]
        else:
            descriptor.floating_point_range = [FloatingPointRange(from_value=float(low), to_value=float(high),
                                                                  step=0.0)]
    return node.declare_parameter(name, default, descriptor).value
