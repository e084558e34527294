"""Start-up and shutdown shared by the drivetrain-twin executables.

Each executable gets ``--help`` (what it does and how far it is implemented), ROS arguments passed through to
rclpy, and a clean exit on SIGINT/SIGTERM without a traceback.
"""
from __future__ import annotations

import argparse
import signal
import sys
from typing import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node


def run_node(make_node: Callable[[], Node], description: str, argv: list[str] | None = None) -> int:
    argv = sys.argv if argv is None else argv
    parser = argparse.ArgumentParser(
        description=description,
        epilog="ROS arguments go after --ros-args, e.g. --ros-args -p name:=value -r __ns:=/twin",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    # SIGTERM (what a process supervisor sends) shuts down like SIGINT.
    signal.signal(signal.SIGTERM, lambda *_: rclpy.try_shutdown())
    node = None
    try:
        node = make_node()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
