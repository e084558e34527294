"""ROS 2 adapter of the inverter + induction motor model: the lead of the motor/gear co-simulation.

Exchange (lock-step, deterministic): the motor publishes torque block n on ``motor/torque``; the gear node
advances on it and answers with the shaft speed at the block's end on ``gear/shaft_speed``; the motor then
computes block n + 1 from that speed. The motor owns the simulated clock and publishes ``/clock`` at each
block start; every message is stamped with the simulated time of its first sample.
"""
from __future__ import annotations

import math
import time

from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.time import Time
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState

from drivetrain_bringup import topics
from drivetrain_bringup.diagnostics import OK, WARN, DiagnosticsPublisher
from drivetrain_bringup.node_main import run_node
from drivetrain_bringup.parameters import declare
from drivetrain_bringup.qos import EXCHANGE, STREAM
from drivetrain_bringup.waveform import MalformedWaveform, Waveform, from_msg, to_msg
from drivetrain_interfaces.msg import WaveformBlock

from .induction_motor import MotorModel, MotorParameters, ShaftMeasurement
from .inverter import InverterParameters

DESCRIPTION = """motor_node: SPWM V/f inverter feeding a dq induction motor (Table 5 of the paper).

Publishes the electromagnetic torque per integration step (motor/torque), the rotor speed at 1 kHz
(motor/speed), sensor_msgs/JointState (motor/joint_state), the simulated clock (/clock) and /diagnostics;
takes the shaft's mean speed and mesh torque over each block from gear_sim_node (gear/shaft_speed).

Parameters: supply_frequency [Hz] (runtime changes ramp), carrier_frequency [Hz], block_duration [s],
integration_rate [Hz], real_time_factor (1.0 paces to the wall clock, 0 runs as fast as the exchange allows),
pinion_inertia [kg m^2], joint_state_rate [Hz]."""

SPEED_DECIMATION_RATE = 1000.0  # [Hz] of motor/speed
WAITING_WARN_AFTER = 2.0  # [s] wall time without an answer from the gear node before a warning
# [s] A reliable DDS sample that is lost on the way is only repaired at the writer's next heartbeat (3 s by
# default in Fast DDS); with one block in flight no later sample reveals the gap. The motor sends the same
# block again when the answer is this late; the gear node answers a repeat with the same speed.
RESEND_AFTER = 0.2


class MotorNode(Node):
    def __init__(self):
        super().__init__("motor_node")
        self._supply = declare(self, "supply_frequency", 60.0, "Inverter output frequency setpoint [Hz]; "
                               "changes ramp at 30 Hz/s", low=0.0, high=120.0)
        carrier = declare(self, "carrier_frequency", 2500.0, "Triangular PWM carrier frequency [Hz]",
                          low=500.0, high=10000.0, read_only=True)
        rate = declare(self, "integration_rate", 100000.0, "Fixed integration rate of the model [Hz]",
                       low=20000.0, high=1000000.0, read_only=True)
        block = declare(self, "block_duration", 0.005, "Simulated time per exchanged block [s]",
                        low=0.0005, high=0.05, read_only=True)
        self._rtf = declare(self, "real_time_factor", 1.0, "Simulated seconds per wall second; 0 runs as "
                            "fast as the exchange allows", low=0.0, high=1000.0)
        pinion = declare(self, "pinion_inertia", 0.005, "Inertia on the motor shaft besides the rotor [kg m^2] "
                         "(the pinion's J1), for the speed prediction within a block", low=0.0, high=10.0,
                         read_only=True)
        joint_rate = declare(self, "joint_state_rate", 50.0, "JointState messages per simulated second [Hz]",
                             low=0.1, high=1000.0, read_only=True)
        inverter = InverterParameters(carrier_frequency=carrier)
        self._model = MotorModel(1.0 / rate, MotorParameters(), inverter, self._supply, pinion_inertia=pinion)
        self._rate = rate
        self._block_steps = max(1, int(round(block * rate)))
        self._speed_every = max(1, int(round(rate / SPEED_DECIMATION_RATE)))
        self._joint_every = max(1, int(round(1.0 / (joint_rate * self._block_steps / rate))))
        self._torque_pub = self.create_publisher(WaveformBlock, topics.MOTOR_TORQUE, EXCHANGE)
        self._speed_pub = self.create_publisher(WaveformBlock, topics.MOTOR_SPEED, STREAM)
        self._joint_pub = self.create_publisher(JointState, topics.MOTOR_JOINT_STATE, 10)
        self._clock_pub = self.create_publisher(ClockMsg, topics.CLOCK, 10)
        self._diagnostics = DiagnosticsPublisher(self, "induction_motor")
        self.create_subscription(WaveformBlock, topics.GEAR_SHAFT_SPEED, self._on_shaft_speed, EXCHANGE)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0, self._report, clock=steady)
        self.create_timer(RESEND_AFTER / 2, self._resend_if_unanswered, clock=steady)
        self._steady = steady
        self._sent = None  # the torque message awaiting its answer
        self._resends = 0
        self._block = 0
        self._angle = 0.0
        self._last_torque = 0.0
        self._last_speed = 0.0
        self._wall_start = time.monotonic()
        self._waiting_since = time.monotonic()
        self._pending = None
        self._pace_timer = None
        self._compute_seconds = 0.0
        self.get_logger().info(f"motor model: {rate:.0f} Hz integration, {self._block_steps} steps per block, "
                               f"supply {self._supply} Hz, real-time factor {self._rtf}")
        self._advance(None)

    # -- exchange --------------------------------------------------------------------------------------
    def _advance(self, shaft: ShaftMeasurement | None) -> None:
        """Compute the next torque block from what the shaft did, then publish it (paced if asked)."""
        started = time.perf_counter()
        first = self._block * self._block_steps
        out = self._model.advance(self._block_steps, shaft)
        self._compute_seconds += time.perf_counter() - started
        stamp_ns = int(round(first / self._rate * 1e9))
        torque = Waveform(out.torque[:, None], self._rate, first, ("electromagnetic_torque",), ("N*m",),
                          stamp_ns, "motor_shaft")
        offset = (-first - 1) % self._speed_every  # steps whose global index + 1 is a multiple of the ratio
        speed_samples = out.speed[offset::self._speed_every]
        speed = Waveform(speed_samples[:, None], self._rate / self._speed_every, (first + offset + 1) //
                         self._speed_every, ("rotor_speed",), ("rad/s",),
                         int(round((first + offset + 1) / self._rate * 1e9)), "motor_shaft")
        self._angle = (self._angle + float(out.speed.mean()) * self._block_steps / self._rate) % (2 * math.pi)
        self._last_torque, self._last_speed = float(out.torque.mean()), float(out.speed[-1])
        self._pending = (torque, speed if speed_samples.size else None, stamp_ns)
        due = self._wall_start + (first / self._rate) / self._rtf if self._rtf > 0 else 0.0
        delay = due - time.monotonic()
        if delay > 0:
            self._pace_timer = self.create_timer(delay, self._publish_pending, clock=self._steady)
        else:
            self._publish_pending()

    def _publish_pending(self) -> None:
        if self._pace_timer is not None:
            self.destroy_timer(self._pace_timer)
            self._pace_timer = None
        torque, speed, stamp_ns = self._pending
        clock = ClockMsg()
        clock.clock = Time(nanoseconds=stamp_ns).to_msg()
        self._clock_pub.publish(clock)
        if self._block % self._joint_every == 0:
            joint = JointState(name=["motor_shaft"], position=[self._angle], velocity=[self._last_speed],
                               effort=[self._last_torque])
            joint.header.stamp = clock.clock
            joint.header.frame_id = "motor_shaft"
            self._joint_pub.publish(joint)
        if speed is not None:
            self._speed_pub.publish(to_msg(speed))
        self._sent = to_msg(torque)
        self._torque_pub.publish(self._sent)
        self._waiting_since = time.monotonic()

    def _resend_if_unanswered(self) -> None:
        if self._sent is not None and time.monotonic() - self._waiting_since > RESEND_AFTER:
            self._torque_pub.publish(self._sent)
            self._waiting_since = time.monotonic()
            self._resends += 1

    def _on_shaft_speed(self, msg: WaveformBlock) -> None:
        try:
            block = from_msg(msg, expected_channels=2)
        except MalformedWaveform as error:
            self.get_logger().error(f"ignoring malformed shaft speed block: {error}")
            return
        if block.first_sample_index != self._block or self._sent is None:
            return  # an answer to an earlier run or a repeat; the exchange waits for block self._block
        self._sent = None
        self._block += 1
        self._advance(ShaftMeasurement(float(block.samples[0, 0]), float(block.samples[0, 1])))

    # -- parameters and status -------------------------------------------------------------------------
    def _on_set_parameters(self, params) -> SetParametersResult:
        for param in params:
            if param.name == "supply_frequency":
                self._model.set_supply_frequency(param.value)
            elif param.name == "real_time_factor":
                self._rtf = param.value
                sim = self._block * self._block_steps / self._rate
                self._wall_start = time.monotonic() - (sim / self._rtf if self._rtf > 0 else 0.0)
        return SetParametersResult(successful=True)

    def _report(self) -> None:
        sim_time = self._block * self._block_steps / self._rate
        waiting = time.monotonic() - self._waiting_since
        values = {"simulated_time_s": sim_time, "resent_blocks": self._resends, "supply_frequency_hz": self._model.frequency,
                  "rotor_speed_rad_s": self._last_speed, "torque_n_m": self._last_torque,
                  "model_compute_s": self._compute_seconds,
                  "wall_s": time.monotonic() - self._wall_start}
        if self._sent is not None and waiting > WAITING_WARN_AFTER:
            self._diagnostics.publish(WARN, f"waiting {waiting:.0f} s for gear_sim_node's shaft speed", values)
        else:
            self._diagnostics.publish(OK, "running", values)

    def destroy_node(self):
        sim_time = self._block * self._block_steps / self._rate
        self.get_logger().info(f"simulated {sim_time:.3f} s; model compute {self._compute_seconds:.3f} s of "
                               f"{time.monotonic() - self._wall_start:.3f} s wall; {self._resends} blocks resent")
        super().destroy_node()


def main(argv=None):
    return run_node(MotorNode, DESCRIPTION, argv)
