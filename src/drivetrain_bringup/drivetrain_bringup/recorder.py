"""recorder: record the graph's topics, as serialized messages, to a rosbag2 bag (metadata.yaml + .mcap).

Log times are the messages' own stamps (/clock: its time), i.e. the graph's simulated time of their first
sample, so the bag keeps the timeline the graph runs on whatever order messages arrive in.
"""
from __future__ import annotations

import time

from rclpy.clock import Clock as RosClock, ClockType
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock

from . import topics
from .bag import BagWriter
from .diagnostics import OK, DiagnosticsPublisher
from .node_main import run_node
from .parameters import declare
from .qos import EXCHANGE, STATE, STREAM

DESCRIPTION = """recorder: write the graph's topics to a rosbag2 bag with MCAP storage (rosbags), the
project's message definitions embedded.

Parameters: bag (output directory, must not exist), topics (list; default every topic of the graph),
compression (none | zstd chunk compression), start_time and stop_time [s of simulated time] (record the
messages stamped in [start_time, stop_time); stop_time > 0 ends the recorder by itself; the ground truth
gear/fault_state is kept from before start_time too). SIGINT or SIGTERM close the bag cleanly."""

STOP_GRACE = 0.1  # [s] of simulated time

# topic -> (message type, QoS): every topic of the graph
GRAPH_TOPICS = {
    topics.MOTOR_TORQUE: ("drivetrain_interfaces/msg/WaveformBlock", EXCHANGE),
    topics.MOTOR_SPEED: ("drivetrain_interfaces/msg/WaveformBlock", STREAM),
    topics.MOTOR_JOINT_STATE: ("sensor_msgs/msg/JointState", 100),
    topics.GEAR_SHAFT_SPEED: ("drivetrain_interfaces/msg/WaveformBlock", EXCHANGE),
    topics.GEAR_ACCELERATION: ("drivetrain_interfaces/msg/WaveformBlock", STREAM),
    topics.GEAR_FAULT_STATE: ("drivetrain_interfaces/msg/FaultState", STATE),
    topics.DETECTOR_REPORT: ("drivetrain_interfaces/msg/FaultReport", 100),
    topics.CLOCK: ("rosgraph_msgs/msg/Clock", 100),
    topics.DIAGNOSTICS: ("diagnostic_msgs/msg/DiagnosticArray", 100),
}


def python_type(msgtype: str):
    package, _, name = msgtype.split("/")
    module = __import__(f"{package}.msg", fromlist=[name])
    return getattr(module, name)


class Recorder(Node):
    def __init__(self):
        super().__init__("recorder")
        path = declare(self, "bag", f"bags/drivetrain_{time.strftime('%Y%m%d_%H%M%S')}",
                       "Output bag directory (must not exist)", read_only=True)
        wanted = declare(self, "topics", list(GRAPH_TOPICS), "Topics to record", read_only=True)
        compression = declare(self, "compression", "none", "none or zstd (MCAP chunk compression)",
                              read_only=True, constraints="none, zstd")
        self._start = declare(self, "start_time", 0.0, "Simulated time from which to record [s]", low=0.0,
                              high=1e9, read_only=True)
        self._stop = declare(self, "stop_time", 0.0, "Simulated time at which to stop (0: never) [s]", low=0.0,
                             high=1e9, read_only=True)
        unknown = [t for t in wanted if t not in GRAPH_TOPICS]
        if unknown:
            raise SystemExit(f"recorder: unknown topics {unknown}; the graph has {', '.join(GRAPH_TOPICS)}")
        self._writer = BagWriter(path, compression)
        self._sim_ns = None
        self.create_subscription(Clock, topics.CLOCK, self._on_clock, 100)
        for topic in wanted:
            msgtype, qos = GRAPH_TOPICS[topic]
            self.create_subscription(python_type(msgtype), topic, self._recorder_for(topic, msgtype), qos,
                                     raw=True)
        self.finished = False
        self._diagnostics = DiagnosticsPublisher(self, "bag_recorder")
        self.create_timer(1.0, self._report, clock=RosClock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"recording {len(wanted)} topics to {path}")

    def _report(self) -> None:
        counts = {f"messages {topic}": n for topic, n in sorted(self._writer.counts.items())}
        self._diagnostics.publish(OK, f"recording to {self._writer.path}", counts)

    def _on_clock(self, msg: Clock) -> None:
        self._sim_ns = msg.clock.sec * 1_000_000_000 + msg.clock.nanosec
        # a little past stop_time, so that the blocks stamped just before it (published after this clock)
        # are in
        if self._stop > 0 and self._sim_ns >= (self._stop + STOP_GRACE) * 1e9 and not self.finished:
            self.finished = True  # run_node then closes the bag and exits
            self.get_logger().info(f"stop_time {self._stop} s reached")

    def _recorder_for(self, topic: str, msgtype: str):
        latched = GRAPH_TOPICS[topic][1] is STATE  # ground truth: kept whatever start_time says
        pytype = python_type(msgtype)

        def record(cdr: bytes) -> None:
            msg = deserialize_message(cdr, pytype)
            stamp = msg.clock if msgtype == "rosgraph_msgs/msg/Clock" else msg.header.stamp
            now = stamp.sec * 1_000_000_000 + stamp.nanosec
            if self.finished or (now < self._start * 1e9 and not latched):
                return
            if self._stop > 0 and now >= self._stop * 1e9:
                return
            self._writer.write(topic if topic.startswith("/") else "/" + topic, msgtype,
                               max(now, int(self._start * 1e9)), cdr)
        return record

    def destroy_node(self):
        self._writer.close()
        counts = ", ".join(f"{t}: {n}" for t, n in sorted(self._writer.counts.items()))
        self.get_logger().info(f"closed {self._writer.path} ({counts})")
        super().destroy_node()


def main(argv=None):
    return run_node(Recorder, DESCRIPTION, argv)
