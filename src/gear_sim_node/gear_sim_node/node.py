"""ROS 2 adapter of the gear pair: advances on the motor's torque blocks, publishes the accelerometers.

Per torque block: advance the gear pair, publish the accelerations (``gear/acceleration``, 20 kHz by default),
answer the motor with the shaft speed at the block's end (``gear/shaft_speed``). A fault or load change
takes effect at the next block; the ground truth goes out latched on ``gear/fault_state`` with the first
accelerometer sample it applies to.
"""
from __future__ import annotations

import time

import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from drivetrain_bringup import topics
from drivetrain_bringup.diagnostics import ERROR, OK, DiagnosticsPublisher
from drivetrain_bringup.node_main import run_node
from drivetrain_bringup.parameters import declare
from drivetrain_bringup.qos import EXCHANGE, STATE, STREAM
from drivetrain_bringup.waveform import MalformedWaveform, Waveform, from_msg, to_msg
from drivetrain_interfaces.msg import FaultState, WaveformBlock

from .accelerometer import Accelerometer
from .drivetrain import ACCELERATION_CHANNELS, DrivetrainConfig, GearPair, rated_load_torque
from .faults import Fault, FaultType

DESCRIPTION = """gear_sim_node: 6-DOF spur gear pair (21/57 teeth) with time-varying mesh stiffness and a
tooth fault on the pinion; advances on motor_node's torque blocks.

Publishes the bearing-housing accelerations of both gears (gear/acceleration, WaveformBlock, m/s^2), the
shaft speed back to the motor (gear/shaft_speed), the ground truth (gear/fault_state, latched) and
/diagnostics.

Parameters: fault_type (healthy, root_fracture, flank_fracture, interior_fatigue) and fault_stage (1-4, 1-4,
1-2), changeable at runtime (set both together with SetParametersAtomically when the current stage does not
exist for the new type); load_torque [N m] on gear 2; noise_std [m/s^2]; output_sample_rate [Hz] and
random_seed (fixed at start)."""

INTEGRATION_RATE = DrivetrainConfig().integration_rate
# The output must carry the inverter lines f_c + 3 f_1 (2680 Hz at 60 Hz) inside the anti-aliasing filter's
# passband, which ends at 0.4 of the output rate.
HIGHEST_LINE = 2680.0
MIN_OUTPUT_RATE = HIGHEST_LINE / 0.4
# The answer to each torque block: what the shaft did over it (block_mean of each), for the motor's prediction.
SHAFT_CHANNELS = ("pinion_speed", "pinion_mesh_torque")
SILENCE_ERROR_AFTER = 2.0  # [s] wall time without a torque block before the gear node reports its peer lost


def allowed_output_rates() -> list[float]:
    return [INTEGRATION_RATE / d for d in range(1, int(INTEGRATION_RATE // MIN_OUTPUT_RATE) + 1)
            if (INTEGRATION_RATE / d).is_integer()]


def check_output_rate(rate: float) -> str | None:
    """None if the rate works, else the reason and what is allowed."""
    if rate not in allowed_output_rates():
        return (f"output_sample_rate {rate:g} Hz must divide the {INTEGRATION_RATE:g} Hz integration rate and be "
                f"at least {MIN_OUTPUT_RATE:g} Hz (to carry f_c + 3 f_1 = {HIGHEST_LINE:g} Hz); allowed: "
                + ", ".join(f"{r:g}" for r in allowed_output_rates()))
    return None


class GearSimNode(Node):
    def __init__(self):
        super().__init__("gear_sim_node")
        fault_type = declare(self, "fault_type", "healthy", "Pinion tooth fault: healthy, root_fracture (TRF), "
                             "flank_fracture (TFF), interior_fatigue (TIFF)",
                             constraints="one of " + ", ".join(t.value for t in FaultType))
        stage = declare(self, "fault_stage", 0, "Fault stage: 1-4 (root_fracture, flank_fracture), 1-2 "
                        "(interior_fatigue); ignored while healthy", low=0, high=4)
        load = declare(self, "load_torque", rated_load_torque(), "Brake torque on gear 2 [N m] (default: the "
                       "motor's rated torque through the gear ratio); changes ramp at 400 N m/s", low=0.0,
                       high=2000.0)
        rate = declare(self, "output_sample_rate", 20000.0, "Accelerometer sample rate [Hz], fixed at start",
                       low=MIN_OUTPUT_RATE, high=INTEGRATION_RATE, read_only=True,
                       constraints="a divisor of the 100 kHz integration rate, >= 6700 Hz")
        noise = declare(self, "noise_std", 0.0, "Additive white sensor noise, standard deviation [m/s^2]",
                        low=0.0, high=1e4)
        seed = declare(self, "random_seed", 0, "Seed of the sensor noise", low=0, high=2**31 - 1,
                       read_only=True)
        reason = check_output_rate(rate)
        if reason:
            raise SystemExit(f"gear_sim_node: {reason}")
        self._fault = self._fault_from(fault_type, stage)
        self._config = DrivetrainConfig()
        self._output_rate, self._noise, self._seed = rate, noise, seed
        self._load = load
        self._accel_pub = self.create_publisher(WaveformBlock, topics.GEAR_ACCELERATION, STREAM)
        self._speed_pub = self.create_publisher(WaveformBlock, topics.GEAR_SHAFT_SPEED, EXCHANGE)
        self._fault_pub = self.create_publisher(FaultState, topics.GEAR_FAULT_STATE, STATE)
        self._diagnostics = DiagnosticsPublisher(self, "gear_pair")
        self.create_subscription(WaveformBlock, topics.MOTOR_TORQUE, self._on_torque, EXCHANGE)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.create_timer(1.0, self._watchdog, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._compute_seconds = 0.0
        self._restart(first_step=0)
        self.get_logger().info(f"gear pair ready: {self._fault.type.value} stage {self._fault.stage}, load "
                               f"{load:.1f} N m, {rate:g} Hz output; waiting for motor_node")

    @staticmethod
    def _fault_from(fault_type: str, stage: int) -> Fault:
        """Raises ValueError with the allowed values."""
        try:
            kind = FaultType(fault_type)
        except ValueError:
            raise ValueError(f"fault_type must be one of {', '.join(t.value for t in FaultType)}; "
                             f"got {fault_type!r}") from None
        return Fault(kind, 0 if kind is FaultType.HEALTHY else stage)

    def _restart(self, first_step: int) -> None:
        """A fresh gear pair at rest, joining the motor's run at ``first_step``."""
        self._gears = GearPair(self._config, self._fault, self._load)
        self._gears.step_index = first_step
        self._sensor = Accelerometer(self._config.integration_rate, self._output_rate,
                                     len(ACCELERATION_CHANNELS), self._noise, self._seed)
        self._next_step = first_step
        self._next_sample = first_step // self._sensor.decimation
        self._pending_fault = None
        self._last_block_first, self._last_answer = -1, None
        self._last_torque_wall = None
        self._reported_silence = False
        self._publish_fault_state(self._next_sample, first_step)

    def _publish_fault_state(self, first_sample: int, first_step: int) -> None:
        msg = FaultState(fault_type=self._fault.type.value, stage=self._fault.stage, first_sample_index=first_sample)
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(round(first_step / self._config.integration_rate
                                                                      * 1e9), 1_000_000_000)
        msg.header.frame_id = "pinion"
        self._fault_pub.publish(msg)

    # -- exchange --------------------------------------------------------------------------------------
    def _on_torque(self, msg: WaveformBlock) -> None:
        try:
            block = from_msg(msg, expected_channels=1)
        except MalformedWaveform as error:
            self.get_logger().error(f"ignoring malformed torque block: {error}")
            return
        if block.sample_rate != self._config.integration_rate:
            self.get_logger().error(f"torque block at {block.sample_rate:g} Hz, this gear model integrates at "
                                    f"{self._config.integration_rate:g} Hz: ignored")
            return
        first = block.first_sample_index
        if first == self._last_block_first:
            self._speed_pub.publish(self._last_answer)  # a resend: the motor missed our answer
            return
        if first != self._next_step:
            if first == 0:
                self.get_logger().warning("motor_node restarted its run: restarting the gear pair from rest at t = 0")
                self._restart(0)
            elif first < self._next_step:
                return  # a stale copy of a block already simulated
            else:
                self.get_logger().warning(f"joining a running motor at step {first} (expected "
                                          f"{self._next_step}): the gear pair starts from rest there")
                self._restart(first)
        if self._last_torque_wall is not None and self._reported_silence:
            self.get_logger().info("motor_node is back: exchange resumed")
        self._last_torque_wall = time.monotonic()
        self._reported_silence = False
        if self._pending_fault is not None:
            self._fault, self._pending_fault = self._pending_fault, None
            self._gears.set_fault(self._fault)
            self._publish_fault_state(self._next_sample, first)
        started = time.perf_counter()
        out = self._gears.advance(block.samples[:, 0])
        accel = self._sensor.process(out.accelerations)
        self._compute_seconds += time.perf_counter() - started
        self._next_step = first + block.samples.shape[0]
        end_ns = round(self._next_step / self._config.integration_rate * 1e9)
        shaft = out.shaft_measurement(self._config.pair.pinion.base_radius)
        speed = Waveform(np.array([[shaft.speed, shaft.torque]]), self._config.integration_rate /
                         block.samples.shape[0], first // block.samples.shape[0], SHAFT_CHANNELS,
                         ("rad/s", "N*m"), end_ns, "pinion")
        self._last_block_first = first
        self._last_answer = to_msg(speed)
        self._speed_pub.publish(self._last_answer)
        if accel.shape[0]:
            stamp = round(self._next_sample / self._output_rate * 1e9)
            self._accel_pub.publish(to_msg(Waveform(accel, self._output_rate, self._next_sample,
                                                    ACCELERATION_CHANNELS, ("m/s^2",) * 4, stamp, "gearbox")))
            self._next_sample += accel.shape[0]

    # -- parameters ------------------------------------------------------------------------------------
    def _on_set_parameters(self, params) -> SetParametersResult:
        values = {p.name: p.value for p in params}
        if "fault_type" in values or "fault_stage" in values:
            current = self._pending_fault or self._fault
            kind = values.get("fault_type", self.get_parameter("fault_type").value)
            stage = values.get("fault_stage", self.get_parameter("fault_stage").value)
            try:
                fault = self._fault_from(kind, stage)
            except ValueError as error:
                hint = "" if "fault_stage" in values else (
                    f" (fault_stage is {stage}; set fault_type and fault_stage together)")
                return SetParametersResult(successful=False, reason=f"{error}{hint}")
            if fault != current:
                self._pending_fault = fault
                self.get_logger().info(f"fault set to {fault.type.value} stage {fault.stage}: applies from the "
                                       "next block")
        if "load_torque" in values:
            self._load = values["load_torque"]
            self._gears.set_load(self._load)
        if "noise_std" in values:
            self._noise = values["noise_std"]
            self._sensor.noise_std = self._noise
        return SetParametersResult(successful=True)

    # -- peers and status ------------------------------------------------------------------------------
    def _watchdog(self) -> None:
        values = {"fault_type": self._fault.type.value, "fault_stage": self._fault.stage,
                  "load_torque_n_m": self._gears.load_torque, "simulated_time_s":
                  self._next_step / self._config.integration_rate, "model_compute_s": self._compute_seconds,
                  "next_sample_index": self._next_sample}
        if self._last_torque_wall is None:
            self._diagnostics.publish(OK, "waiting for motor_node", values)
            return
        silent = time.monotonic() - self._last_torque_wall
        if silent > SILENCE_ERROR_AFTER:
            if not self._reported_silence or int(silent) % 10 == 0:
                self.get_logger().error(f"motor_node silent for {silent:.0f} s: the gear pair is not advancing")
            self._reported_silence = True
            self._diagnostics.publish(ERROR, f"motor_node silent for {silent:.0f} s; not advancing", values)
        else:
            self._diagnostics.publish(OK, "running", values)

    def destroy_node(self):
        self.get_logger().info(f"simulated {self._next_step / self._config.integration_rate:.3f} s; model "
                               f"compute {self._compute_seconds:.3f} s")
        super().destroy_node()


def main(argv=None):
    return run_node(GearSimNode, DESCRIPTION, argv)
