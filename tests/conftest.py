"""Shared test set-up: every test run gets its own DDS domain, discovery stays on this host."""
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
HELPERS = Path(__file__).resolve().parent / "helpers"

# Before anything imports rclpy: a domain of our own so that parallel runs (CI, a developer's demo) never
# see each other, and localhost-only discovery.
os.environ.setdefault("ROS_DOMAIN_ID", str(10 + os.getpid() % 200))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"


@pytest.fixture
def ros_node(request):
    """A fresh rclpy context and node for a test; torn down afterwards."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node(f"test_{request.node.name[:40]}".replace("[", "_").replace("]", "_").replace("-", "_"),
                             context=context)
    yield node
    node.destroy_node()
    rclpy.shutdown(context=context)


def spin_until(node, predicate, timeout: float, step: float = 0.05) -> bool:
    """Spin ``node`` until ``predicate()`` is true or ``timeout`` seconds pass; return the predicate."""
    from rclpy.executors import SingleThreadedExecutor

    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    deadline = time.monotonic() + timeout
    try:
        while not predicate():
            if time.monotonic() > deadline:
                return False
            executor.spin_once(timeout_sec=step)
        return True
    finally:
        executor.remove_node(node)
        executor.shutdown()  # while the node's context lives (see helpers/ros2param.py)


def start_process(*args: str, **kwargs) -> subprocess.Popen:
    """Start a child in the test's environment, its stdout and stderr captured together as text."""
    return subprocess.Popen(list(args), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kwargs)


from drivetrain_lab.graph import stop as stop_process  # noqa: E402,F401  (re-exported: SIGINT, then exit code and output)


PYTHON = sys.executable
