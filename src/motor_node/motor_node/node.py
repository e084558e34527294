"""ROS 2 adapter of the inverter-fed induction motor: the lead side of the lock-step motor/gear exchange.

The exchange rules are ``drivetrain_model.exchange.MotorExchange``'s; this node carries its blocks over DDS:
torque block n goes out on ``motor/torque``, its answer comes back on ``gear/shaft_speed``, and the answer
yields block n + 1. Every message is stamped with the simulated time of its first sample, so each drivetrain's
streams carry its own simulated time; with ``publish_clock`` (the default) the motor also publishes ``/clock``
at each block start, which only one drivetrain of a DDS domain may do (several would mix their times).
"""
from __future__ import annotations

import math
import secrets
import time

from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.time import Time
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState

from drivetrain_interfaces.msg import WaveformBlock
from drivetrain_model.exchange import ExchangeError, MotorExchange, ShaftAnswer, TorqueBlock
from drivetrain_model.inverter import SupplyProfile
from drivetrain_model.induction_motor import (STALL_AFTER, MotorModel, ShaftMeasurement, StallWatch,
                                              check_supply_frequency)
from drivetrain_model.description import DescriptionError
from drivetrain_model.description import load as load_description
from drivetrain_ros import streams, topics
from drivetrain_ros.diagnostics import ERROR, OK, WARN, DiagnosticsPublisher, ProblemLog
from drivetrain_ros.node_main import StartupRefused, run_node
from drivetrain_ros.parameters import declare
from drivetrain_ros.waveform import MalformedWaveform, Waveform, from_msg, to_msg

DESCRIPTION = """motor_node: SPWM V/f inverter feeding a dq induction motor (by default Table 5 of the paper).

Publishes the electromagnetic torque per integration step (motor/torque), the rotor speed at 1 kHz
(motor/speed), the stator phase currents at the current probes' rate (motor/current, 20 kHz by default),
sensor_msgs/JointState (motor/joint_state), the simulated clock (/clock) and /diagnostics;
takes the shaft's mean speed and mesh torque over each block from gear_sim_node (gear/shaft_speed).

Parameters: drivetrain (a packaged preset or a description file: the motor, the inverter, the integration
rate, the current probes; fixed at start), supply_frequency [Hz] (runtime changes ramp), supply_profile
('t0:f0, t1:f1, ...' s:Hz, a setpoint over time: ramps and sweeps), block_duration [s], real_time_factor (1.0
paces to the wall clock, 0 runs as fast as the exchange allows), joint_state_rate [Hz], stream_period [s]
(the simulated time gathered into each current and speed message)."""

SPEED_DECIMATION_RATE = 1000.0  # [Hz] of motor/speed
WAITING_WARN_AFTER = 2.0  # [s] wall time without an answer from the gear node before a warning
WAITING_ERROR_AFTER = 10.0  # [s] ... and before an error: the gear node is lost
# [s] A reliable DDS sample that is lost on the way is only repaired at the writer's next heartbeat (3 s by
# default in Fast DDS); with one block in flight no later sample reveals the gap. The motor sends the same
# block again when the answer is this late; the gear side answers a repeat with the same answer.
RESEND_AFTER = 0.2
# [s] wall time waiting for an answer after which the current and speed samples gathered for the next message go
# out as they are: a recorder then has every sample of the blocks the motor computed before its peer stopped
HOLD_AT_MOST = 0.5


class MotorNode(Node):
    def __init__(self):
        super().__init__("motor_node")
        name = declare(self, "drivetrain", "paper", "The drivetrain: a packaged preset (paper, ...) or a "
                       "description file; gives the motor, the inverter and the integration rate", read_only=True)
        try:
            description = load_description(name)
        except DescriptionError as error:
            raise StartupRefused(error) from None
        config = description.drivetrain
        inverter = config.inverter
        supply = declare(self, "supply_frequency", inverter.rated_frequency, "Inverter output frequency "
                         f"setpoint [Hz]; changes ramp at {inverter.frequency_ramp:g} Hz/s", low=0.0,
                         high=inverter.max_frequency)
        profile = declare(self, "supply_profile", "", "Supply-frequency setpoint over time instead of "
                          "supply_frequency: 't0:f0, t1:f1, ...' in s (from when it is set) and Hz, linear between "
                          "the points (ramps, sweeps), the last frequency after them; empty: supply_frequency")
        block = declare(self, "block_duration", 0.005, "Simulated time per exchanged block [s]",
                        low=0.0005, high=0.05, read_only=True)
        self._rtf = declare(self, "real_time_factor", 1.0, "Simulated seconds per wall second; 0 runs as "
                            "fast as the exchange allows", low=0.0, high=1000.0)
        joint_rate = declare(self, "joint_state_rate", 50.0, "JointState messages per simulated second [Hz]",
                             low=0.1, high=1000.0, read_only=True)
        period = declare(self, "stream_period", streams.STREAM_PERIOD, "Simulated time of samples gathered into "
                         "each motor/current and motor/speed message [s]; 0: one message per exchanged block",
                         low=0.0, high=1.0, read_only=True)
        self._publishes_clock = declare(self, "publish_clock", True, "Publish /clock (the simulated time at each "
                                        "block start); only one drivetrain in a domain may: false for the "
                                        "others of a plant", read_only=True)
        self._inverter = inverter
        rate = config.integration_rate
        try:
            model = MotorModel(config.dt, config.motor, inverter, supply,
                               pinion_inertia=config.dynamics.pinion_inertia)
            if profile.strip():
                model.set_supply_profile(SupplyProfile.parse(profile))
        except ValueError as error:
            raise StartupRefused(error) from None
        block_steps = max(1, int(round(block * rate)))
        # a fresh id for every start, so that the gear side knows a restart for one (see drivetrain_model.exchange)
        try:
            self._exchange = MotorExchange(model, block_steps, secrets.randbelow(2**63 - 1) + 1,
                                           description.current_sensor)
        except ValueError as error:
            raise StartupRefused(f"current_sensor: {error}") from None
        self._current_rate = description.current_sensor.output_rate
        self._rate = rate
        self._speed_every = max(1, int(round(rate / SPEED_DECIMATION_RATE)))
        self._joint_every = max(1, int(round(1.0 / (joint_rate * block_steps / rate))))
        self._current_batcher = streams.StreamBatcher.for_period(period, self._current_rate)
        self._speed_batcher = streams.StreamBatcher.for_period(period, rate / self._speed_every)
        self._torque_pub = self.create_publisher(WaveformBlock, topics.MOTOR_TORQUE,
                                                 topics.GRAPH_TOPICS[topics.MOTOR_TORQUE].qos)
        self._speed_pub = self.create_publisher(WaveformBlock, topics.MOTOR_SPEED,
                                                topics.GRAPH_TOPICS[topics.MOTOR_SPEED].qos)
        self._current_pub = self.create_publisher(WaveformBlock, topics.MOTOR_CURRENT,
                                                  topics.GRAPH_TOPICS[topics.MOTOR_CURRENT].qos)
        self._joint_pub = self.create_publisher(JointState, topics.MOTOR_JOINT_STATE, 10)
        self._clock_pub = self.create_publisher(ClockMsg, topics.CLOCK, 10) if self._publishes_clock else None
        self._diagnostics = DiagnosticsPublisher(self, "induction_motor")
        self.create_subscription(WaveformBlock, topics.GEAR_SHAFT_SPEED, self._on_shaft_speed,
                                 topics.GRAPH_TOPICS[topics.GEAR_SHAFT_SPEED].qos)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0, self._report, clock=self._steady)
        self.create_timer(RESEND_AFTER / 2, self._resend_if_unanswered, clock=self._steady)
        self._sent: WaveformBlock | None = None  # the torque message awaiting its answer
        self._sent_at = time.monotonic()  # when it was first sent
        self._resends = 0
        self._stall = StallWatch()
        self._log_problem = ProblemLog(self.get_logger().error)
        self._stalled = False
        self._angle = 0.0
        self._last_torque = 0.0
        self._last_speed = 0.0
        self._wall_start = time.monotonic()
        self._last_sent = time.monotonic()
        self._due: TorqueBlock | None = None  # the block a pace timer is to publish
        self._compute_seconds = 0.0
        self.get_logger().info(f"motor model: {rate:.0f} Hz integration, {block_steps} steps per block, "
                               f"supply {supply} Hz, real-time factor {self._rtf}; run {self._exchange.run}")
        self._torque_sent_for: int | None = None  # the first step of the block whose torque is out
        self._publish_when_due(self._timed(self._exchange.start, self._torque_at_once))

    @property
    def _simulated_time(self) -> float:
        return self._exchange.block * self._exchange.block_steps / self._rate

    # -- exchange --------------------------------------------------------------------------------------
    def _timed(self, compute, *args) -> TorqueBlock:
        started = time.perf_counter()
        block = compute(*args)
        self._compute_seconds += time.perf_counter() - started
        return block

    def _due_at(self, first_step: int) -> float:
        """The wall time a block starting at ``first_step`` is due (real_time_factor > 0; 0: at once)."""
        return self._wall_start + (first_step / self._rate) / self._rtf if self._rtf > 0 else 0.0

    def _torque_at_once(self, run: int, first_step: int, torque) -> None:
        """A block's torque as soon as the model has it, before the current probes are sampled, if it is due."""
        if self._due_at(first_step) <= time.monotonic():
            started = time.perf_counter()
            self._publish_torque(run, first_step, torque)
            self._compute_seconds -= time.perf_counter() - started  # called within the model's time

    def _publish_torque(self, run: int, first_step: int, torque) -> None:
        self._sent = to_msg(Waveform(torque[:, None], self._rate, first_step, topics.TORQUE_CHANNELS, ("N*m",),
                                     int(round(first_step / self._rate * 1e9)), "motor_shaft", run))
        self._torque_pub.publish(self._sent)
        self._torque_sent_for = first_step
        self._last_sent = self._sent_at = time.monotonic()

    def _publish_when_due(self, block: TorqueBlock) -> None:
        """Publish ``block`` now, or when the wall clock reaches its simulated time (real_time_factor > 0)."""
        delay = self._due_at(block.first_step) - time.monotonic()
        if delay > 0:
            self._due = block
            timer = None

            def publish_once() -> None:
                # A timer is periodic, and the executor may hold a second event of it queued when the first
                # runs: the block goes out once, and a late event of this timer finds another block due, or none.
                self.destroy_timer(timer)
                if self._due is block:
                    self._due = None
                    self._publish(block)

            timer = self.create_timer(delay, publish_once, clock=self._steady)
        else:
            self._publish(block)

    def _publish(self, block: TorqueBlock) -> None:
        first, n = block.first_step, block.torque.shape[0]
        if self._torque_sent_for != first:  # the torque first: the gear side waits for it
            self._publish_torque(block.run, first, block.torque)
        stamp_ns = int(round(first / self._rate * 1e9))
        self._angle = (self._angle + float(block.speed.mean()) * n / self._rate) % (2 * math.pi)
        self._last_torque, self._last_speed = float(block.torque.mean()), float(block.speed[-1])
        clock = ClockMsg(clock=Time(nanoseconds=stamp_ns).to_msg())
        if self._clock_pub is not None:
            self._clock_pub.publish(clock)
        if block.index % self._joint_every == 0:
            joint = JointState(name=["motor_shaft"], position=[self._angle], velocity=[self._last_speed],
                               effort=[self._last_torque])
            joint.header.stamp = clock.clock
            joint.header.frame_id = "motor_shaft"
            self._joint_pub.publish(joint)
        speed_first, speed = block.speed_samples(self._speed_every)
        self._publish_samples(self._current_batcher.add(block.first_current_sample, block.run, block.currents),
                              self._speed_batcher.add(speed_first, block.run, speed))
        stalled = self._stall.update(first / self._rate, self._last_speed, self._exchange.model.synchronous_speed)
        if stalled and not self._stalled:
            self.get_logger().warning(self._stall_text())
        self._stalled = stalled

    def _publish_samples(self, currents: list[streams.Batch], speeds: list[streams.Batch]) -> None:
        for batch in currents:
            self._current_pub.publish(streams.stator_current(batch.parts[0], self._current_rate, batch.first_sample,
                                                             batch.run))
        for batch in speeds:
            self._speed_pub.publish(streams.rotor_speed(batch.parts[0], self._rate / self._speed_every,
                                                        batch.first_sample, batch.run))

    def _resend_if_unanswered(self) -> None:
        if self._sent is not None and time.monotonic() - self._last_sent > RESEND_AFTER:
            self._torque_pub.publish(self._sent)
            self._last_sent = time.monotonic()
            self._resends += 1

    def _on_shaft_speed(self, msg: WaveformBlock) -> None:
        try:
            answer = from_msg(msg, expected_names=topics.SHAFT_CHANNELS)
        except MalformedWaveform as error:
            self._log_problem(f"ignoring malformed shaft speed block: {error}", kind=str(error).split(":")[0])
            return
        speed, torque = answer.samples[0]
        try:
            block = self._timed(self._exchange.on_answer, ShaftAnswer(
                answer.run_id, answer.first_sample_index, answer.first_sample_index + 1,
                ShaftMeasurement(float(speed), float(torque))), self._torque_at_once)
        except ExchangeError as error:
            self._log_problem(f"ignoring shaft speed block: {error}", kind="an answer no gear pair gives")
            return
        if block is not None:
            if self._torque_sent_for != block.first_step:
                self._sent = None  # the answered block's torque is no longer to be resent; the next is not out yet
            self._publish_when_due(block)

    # -- parameters and status -------------------------------------------------------------------------
    def _validate_parameters(self, params) -> SetParametersResult:
        for param in params:
            try:
                if param.name == "supply_frequency":
                    check_supply_frequency(self._inverter, param.value)
                elif param.name == "supply_profile" and param.value.strip():
                    check_supply_frequency(self._inverter, SupplyProfile.parse(param.value).highest)
            except ValueError as error:
                return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, params) -> None:
        for param in params:
            if param.name == "supply_profile":
                profile = self.get_parameter("supply_profile").value
                if profile.strip():
                    self._exchange.model.set_supply_profile(SupplyProfile.parse(profile))
                else:
                    self._exchange.model.set_supply_frequency(self.get_parameter("supply_frequency").value)
            elif param.name == "supply_frequency":
                self._exchange.model.set_supply_frequency(param.value)
            elif param.name == "real_time_factor":
                self._rtf = param.value
                sim = self._simulated_time
                self._wall_start = time.monotonic() - (sim / self._rtf if self._rtf > 0 else 0.0)

    def _stall_text(self) -> str:
        synchronous = self._exchange.model.synchronous_speed
        return (f"stalled: rotor at {self._last_speed:.1f} rad/s, {self._last_speed / synchronous:.0%} of the "
                f"synchronous {synchronous:.1f} rad/s for over {STALL_AFTER:g} s (a load beyond the breakdown "
                "torque?)")

    def _report(self) -> None:
        waiting = time.monotonic() - self._sent_at
        if self._sent is not None and waiting > HOLD_AT_MOST:
            self._publish_samples(self._current_batcher.flush(), self._speed_batcher.flush())
        values = {"simulated_time_s": self._simulated_time, "resent_blocks": self._resends,
                  "supply_frequency_hz": self._exchange.model.frequency, "rotor_speed_rad_s": self._last_speed,
                  "torque_n_m": self._last_torque, "model_compute_s": self._compute_seconds,
                  "wall_s": time.monotonic() - self._wall_start, "run_id": self._exchange.run}
        if self._sent is not None and waiting > WAITING_WARN_AFTER:
            peers = self._torque_pub.get_subscription_count()
            level = ERROR if waiting > WAITING_ERROR_AFTER or peers == 0 else WARN
            who = "no gear_sim_node subscribes to motor/torque" if peers == 0 else "gear_sim_node does not answer"
            self._diagnostics.publish(level, f"{who}: waiting {waiting:.0f} s for the answer to block "
                                             f"{self._exchange.block} (resent {self._resends} times in all)", values)
        elif self._stalled:
            self._diagnostics.publish(WARN, self._stall_text(), values)
        elif self._clock_pub is not None and self.count_publishers(topics.CLOCK) > 1:
            self._diagnostics.publish(WARN, f"another node publishes {topics.CLOCK} too: two simulated times mix "
                                            "there; set publish_clock false on all drivetrains but one", values)
        elif self._exchange.model.frequency == 0.0:
            self._diagnostics.publish(OK, "stopped: supply frequency 0 Hz", values)
        else:
            self._diagnostics.publish(OK, "running", values)

    def destroy_node(self):
        self._publish_samples(self._current_batcher.flush(), self._speed_batcher.flush())
        self.get_logger().info(f"simulated {self._simulated_time:.3f} s; model compute {self._compute_seconds:.3f} "
                               f"s of {time.monotonic() - self._wall_start:.3f} s wall; {self._resends} blocks "
                               "resent")
        super().destroy_node()


def main(argv=None):
    return run_node(MotorNode, DESCRIPTION, argv)
