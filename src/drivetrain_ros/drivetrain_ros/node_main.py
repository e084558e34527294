"""Start-up and shutdown shared by the drivetrain-twin executables.

Each executable gets ``--help`` (what it does and its parameters), ROS arguments passed through to rclpy, a
one-line refusal with exit status 2 for start-up values it cannot work with, a clean exit on SIGINT/SIGTERM
without a traceback, and its BLAS on one thread (``blas``: the nodes share the cores).
"""
from __future__ import annotations

import argparse
import signal
import sys
import threading
from typing import Callable

import rclpy
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from .blas import one_blas_thread


class StartupRefused(Exception):
    """A node cannot start with the values it was given; the text says which and why."""


def run_node(make_node: Callable[[], Node], description: str, argv: list[str] | None = None) -> int:
    argv = sys.argv if argv is None else argv
    parser = argparse.ArgumentParser(
        description=description,
        epilog="ROS arguments go after --ros-args, e.g. --ros-args -p name:=value -r __ns:=/twin",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    one_blas_thread()
    # Our own SIGINT/SIGTERM handling instead of rclpy's: rclpy's handler shuts the context down at once,
    # and the node could then no longer log its closing summary (rosout needs the context).
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = threading.Event()
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stop.set())
    node = None
    # rclpy's EventsExecutor (experimental in Jazzy) dispatches from the middleware's events instead of
    # rebuilding a wait set per spin: the lock-step exchange runs about 30 % faster than on the
    # SingleThreadedExecutor (bench/graph.py, interleaved: 2.9-3.0 against 2.2-2.25).
    executor = EventsExecutor()
    try:
        try:
            node = make_node()
        except (InvalidParameterValueException, InvalidParameterTypeException, StartupRefused):
            raise
        except Exception as error:  # noqa: BLE001  whatever else stops the start, in one line too
            raise StartupRefused(f"{type(error).__name__}: {error}") from None
        executor.add_node(node)
        # a node that has done its job sets ``finished`` (the recorder at its stop_time)
        while not stop.is_set() and rclpy.ok() and not getattr(node, "finished", False):
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (InvalidParameterValueException, InvalidParameterTypeException, StartupRefused) as error:
        # a start-up parameter outside its range, of the wrong type, or refused by the node: say which
        print(f"{parser.prog}: refused to start: {error}", file=sys.stderr, flush=True)
        return 2
    finally:
        if node is not None:
            executor.remove_node(node)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
