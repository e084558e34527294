"""Run the graph's executables as real processes, talk to them as the ros2 CLI does, and collect what they
publish (tests, benches, the demo and the bag recording)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time

import rclpy
from ament_index_python.packages import get_package_prefix
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.context import Context
from rclpy.experimental import EventsExecutor
from std_msgs.msg import String

from drivetrain_interfaces.msg import FaultReport, FaultState, WaveformBlock, WindowView
from drivetrain_ros import topics
from drivetrain_ros.diagnostics import hardware_id
from drivetrain_ros.waveform import MalformedWaveform, from_msg


def executable(package: str, name: str | None = None) -> str:
    """Where `ros2 run <package> <name>` finds the executable (name defaults to the package's)."""
    return os.path.join(get_package_prefix(package), "lib", package, name or package)


_domains = iter(range(int(os.environ.get("ROS_DOMAIN_ID", "0")) + 1, 10**6))


def fresh_domain() -> int:
    """A DDS domain of its own for one graph, so that graphs in one test run never see each other."""
    return next(_domains) % 230 + 1


def domain_env(domain: int | None, extra: dict | None = None) -> dict:
    env = dict(os.environ, **(extra or {}))
    if domain is not None:
        env["ROS_DOMAIN_ID"] = str(domain)
    return env


def start_node(package: str, domain: int | None = None, params_file: str | None = None,
               executable_name: str | None = None, namespace: str | None = None, netns: str | None = None,
               env: dict | None = None, **params) -> subprocess.Popen:
    """Start an executable as `ros2 run` does, with ``-p`` parameters, a parameter file, a namespace
    (``-r __ns:=``), in a network namespace (``ip netns exec``) and with extra environment variables."""
    args = [executable(package, executable_name)]
    if params or params_file or namespace:
        args.append("--ros-args")
    if namespace:
        args += ["-r", f"__ns:={namespace}"]
    if params_file:
        args += ["--params-file", params_file]
    if params:
        for name, value in params.items():
            text = "[" + ", ".join(map(str, value)) + "]" if isinstance(value, (list, tuple)) else value
            args += ["-p", f"{name}:={text}"]
    return subprocess.Popen(in_netns(netns) + args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=domain_env(domain, env))


def in_netns(netns: str | None) -> list[str]:
    """The command prefix that runs a command in network namespace ``netns`` (none for None)."""
    return ["ip", "netns", "exec", netns] if netns else []


def stop(proc: subprocess.Popen, timeout: float = 15.0) -> tuple[int, str]:
    if proc.poll() is None:
        proc.send_signal(subprocess.signal.SIGINT)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
        return -999, out
    return proc.returncode, out


def _parameter_tool(args: list[str], domain: int | None, netns: str | None = None, env: dict | None = None) -> dict:
    run = subprocess.run(in_netns(netns) + [sys.executable, "-m", "drivetrain_lab.parameter_client", *args],
                         capture_output=True, text=True, timeout=90, env=domain_env(domain, env))
    lines = run.stdout.strip().splitlines()
    if not lines:
        raise RuntimeError(f"parameter_client {' '.join(args)} printed nothing (exit {run.returncode}):\n"
                           f"{run.stderr}")
    return json.loads(lines[-1])


def set_parameters(node: str, domain: int | None = None, netns: str | None = None, env: dict | None = None,
                   **params) -> dict:
    """Set parameters from a third process (SetParametersAtomically); returns {"successful", "reason"}."""
    return _parameter_tool([node] + [f"{k}:={v}" for k, v in params.items()], domain, netns, env)


def get_parameters(node: str, names, domain: int | None = None) -> dict:
    """Parameter values from a third process: {name: value}, or {"error": ...} when the node does not answer."""
    return _parameter_tool(["--get", node, *names], domain)


def reached(blocks: list) -> float:
    """The simulated time [s] a stream's received blocks (in order) reach; 0 before the first."""
    return blocks[-1].next_sample_index / blocks[-1].sample_rate if blocks else 0.0


class Collector:
    """A node in its own context, spinning in a thread, keeping everything the graph publishes."""

    def __init__(self, domain: int | None = None, namespace: str = "/"):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain)
        # the graph's relative topic names resolve in ``namespace``: one drivetrain of a plant
        self.node = rclpy.create_node("test_collector", namespace=namespace, context=self.context)
        self.lock = threading.RLock()
        self.accel, self.motor_speed, self.fault_states, self.diagnostics, self.reports = [], [], [], [], []
        self.windows, self.keyphasor, self.descriptions, self.currents = [], [], [], []
        for msgtype, name, store, waveform in (
                (WaveformBlock, topics.GEAR_ACCELERATION, self.accel, True),
                (WaveformBlock, topics.GEAR_KEYPHASOR, self.keyphasor, True),
                (String, topics.GEAR_DRIVETRAIN, self.descriptions, False),
                (WaveformBlock, topics.MOTOR_SPEED, self.motor_speed, True),
                (WaveformBlock, topics.MOTOR_CURRENT, self.currents, True),
                (FaultState, topics.GEAR_FAULT_STATE, self.fault_states, False),
                (DiagnosticArray, topics.DIAGNOSTICS, self.diagnostics, False),
                (FaultReport, topics.DETECTOR_REPORT, self.reports, False),
                (WindowView, topics.DETECTOR_WINDOW, self.windows, False)):
            self.node.create_subscription(msgtype, name, self._keep(store, waveform), topics.GRAPH_TOPICS[name].qos)
        # the nodes' executor: a SingleThreadedExecutor rebuilds its wait set of a dozen subscriptions at every
        # spin, and took as much CPU beside a running graph as one of its nodes
        self.executor = EventsExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._running = True
        self._thread.start()

    def _keep(self, store, waveform=False):
        def callback(msg):
            try:
                item = from_msg(msg) if waveform else msg
            except MalformedWaveform:
                return  # tests that publish malformed blocks look at the detector's answer, not at these
            with self.lock:
                store.append(item)
        return callback

    def _spin(self):
        while self._running and self.context.ok():
            self.executor.spin_once(timeout_sec=0.05)

    def wait_for(self, predicate, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                if predicate(self):
                    return True
            time.sleep(0.02)
        return False

    def recorded(self, topic: str) -> int:
        """Messages of ``topic`` the recorder says it has written (from its /diagnostics)."""
        key = f"messages {topics.absolute(topic)}"
        recorder = hardware_id(self.node.get_namespace(), "bag_recorder")
        counts = [int(v.value) for d in self.diagnostics for s in d.status if s.hardware_id == recorder
                  for v in s.values if v.key == key]
        return max(counts, default=0)

    def publishers_of(self, topic: str) -> int:
        return self.node.count_publishers(topic)

    def accel_samples_after(self) -> int:
        return self.accel[-1].next_sample_index if self.accel else 0

    def accel_seconds(self) -> float:
        """Simulated time the accelerometer stream has reached [s]."""
        return reached(self.accel)

    def close(self):
        self._running = False
        self._thread.join(timeout=5)
        self.executor.remove_node(self.node)
        # while the context lives: rclpy's executor finalizer raises once its context is shut down
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
