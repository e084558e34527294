"""The graph's topics: name, message type and QoS of each, defined once for publishers, subscribers and bags.

Names are relative, so that a namespace moves the whole graph; /clock and /diagnostics are the standard
absolute ones. A bag stores the resolved name (``absolute``).
"""
from __future__ import annotations

from dataclasses import dataclass

from rclpy.qos import QoSProfile

from .qos import EXCHANGE, STATE, STREAM

MOTOR_TORQUE = "motor/torque"  # WaveformBlock, electromagnetic torque [N*m] per integration step
MOTOR_SPEED = "motor/speed"  # WaveformBlock, rotor speed [rad/s] at 1 kHz
MOTOR_CURRENT = "motor/current"  # WaveformBlock, stator phase currents [A] at the current probes' rate
MOTOR_JOINT_STATE = "motor/joint_state"  # sensor_msgs/JointState of the motor shaft
# WaveformBlock, one sample per torque block: the block's mean pinion speed [rad/s] and mesh torque [N*m]
GEAR_SHAFT_SPEED = "gear/shaft_speed"
GEAR_ACCELERATION = "gear/acceleration"  # WaveformBlock, bearing-housing accelerations [m/s^2]
# WaveformBlock, the once-per-revolution pulse of the pinion [1 high, 0 low] at the accelerometers' instants
GEAR_KEYPHASOR = "gear/keyphasor"
GEAR_DRIVETRAIN = "gear/drivetrain"  # std_msgs/String, latched: the drivetrain description (YAML) simulated
GEAR_FAULT_STATE = "gear/fault_state"  # FaultState, ground truth, latched
DETECTOR_REPORT = "detector/report"  # FaultReport
DETECTOR_WINDOW = "detector/window"  # WindowView: spectrum, TSA and phase portrait of each analysed window
CLOCK = "/clock"
DIAGNOSTICS = "/diagnostics"

# Channels of the WaveformBlock streams
ACCELERATION_CHANNELS = ("pinion_accel_x", "pinion_accel_y", "gear_accel_x", "gear_accel_y")  # [m/s^2]
SHAFT_CHANNELS = ("pinion_speed", "pinion_mesh_torque")  # [rad/s], [N*m]
TORQUE_CHANNELS = ("electromagnetic_torque",)  # [N*m]
SPEED_CHANNELS = ("rotor_speed",)  # [rad/s]
CURRENT_CHANNELS = ("phase_a_current", "phase_b_current", "phase_c_current")  # [A]
KEYPHASOR_CHANNELS = ("pinion_keyphasor",)  # [1]


@dataclass(frozen=True)
class Topic:
    name: str
    msgtype: str  # "package/msg/Name"
    qos: QoSProfile | int

    @property
    def latched(self) -> bool:
        return self.qos is STATE


GRAPH_TOPICS = {topic.name: topic for topic in (
    Topic(MOTOR_TORQUE, "drivetrain_interfaces/msg/WaveformBlock", EXCHANGE),
    Topic(MOTOR_SPEED, "drivetrain_interfaces/msg/WaveformBlock", STREAM),
    Topic(MOTOR_CURRENT, "drivetrain_interfaces/msg/WaveformBlock", STREAM),
    Topic(MOTOR_JOINT_STATE, "sensor_msgs/msg/JointState", 100),
    Topic(GEAR_SHAFT_SPEED, "drivetrain_interfaces/msg/WaveformBlock", EXCHANGE),
    Topic(GEAR_ACCELERATION, "drivetrain_interfaces/msg/WaveformBlock", STREAM),
    Topic(GEAR_KEYPHASOR, "drivetrain_interfaces/msg/WaveformBlock", STREAM),
    Topic(GEAR_FAULT_STATE, "drivetrain_interfaces/msg/FaultState", STATE),
    Topic(GEAR_DRIVETRAIN, "std_msgs/msg/String", STATE),
    Topic(DETECTOR_REPORT, "drivetrain_interfaces/msg/FaultReport", 100),
    Topic(DETECTOR_WINDOW, "drivetrain_interfaces/msg/WindowView", 10),
    Topic(CLOCK, "rosgraph_msgs/msg/Clock", 100),
    Topic(DIAGNOSTICS, "diagnostic_msgs/msg/DiagnosticArray", 100),
)}


def absolute(name: str) -> str:
    """The name a topic has in a bag recorded in the root namespace."""
    return name if name.startswith("/") else "/" + name


def relative(name: str) -> str:
    """The graph's name of a topic as a bag in the root namespace stores it (``absolute`` undone)."""
    return name if name in GRAPH_TOPICS else name.removeprefix("/")


def stamp_ns(name: str, msg) -> int | None:
    """The simulated time [ns] a message of topic ``name`` carries (its header's, /clock's own); None for an
    unstamped one (the drivetrain description)."""
    if name == CLOCK:
        stamp = msg.clock
    elif hasattr(msg, "header"):
        stamp = msg.header.stamp
    else:
        return None
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def message_class(msgtype: str):
    """The Python class of a "package/msg/Name" type."""
    package, _, name = msgtype.split("/")
    module = __import__(f"{package}.msg", fromlist=[name])
    return getattr(module, name)
