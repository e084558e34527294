"""ROS 2 adapter of the gear pair: the answering side of the lock-step motor/gear exchange.

The exchange rules are ``drivetrain_model.exchange.GearExchange``'s; this node carries them over DDS. Each
torque block is answered on ``gear/shaft_speed`` at once; its accelerations (20 kHz by default) and key-phasor
are gathered over ``stream_period`` and go out on ``gear/acceleration`` and ``gear/keyphasor`` (the answer is
on the exchange's critical path, the streams are not). A fault or load change takes effect at the next block;
the ground truth goes out latched on ``gear/fault_state`` with the first accelerometer sample it applies to.
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from std_msgs.msg import String

from drivetrain_interfaces.msg import FaultState, WaveformBlock
from drivetrain_model.sampling import lowest_output_rate, output_rate_problem
from drivetrain_model.drivetrain import check_load_torque
from drivetrain_model.exchange import AppliedFault, ExchangeError, GearExchange, GearStep, ShaftAnswer
from drivetrain_model.faults import ALL_FAULTS, STAGES, Fault, FaultType
from drivetrain_model.parameters import LoadFluctuation
from drivetrain_model.description import DescriptionError, to_yaml
from drivetrain_model.description import load as load_description
from drivetrain_ros import streams, topics
from drivetrain_ros.diagnostics import ERROR, OK, WARN, DiagnosticsPublisher, ProblemLog
from drivetrain_ros.node_main import StartupRefused, run_node
from drivetrain_ros.parameters import declare
from drivetrain_ros.waveform import MalformedWaveform, Waveform, from_msg, to_msg

DESCRIPTION = """gear_sim_node: 6-DOF spur gear pair (by default the paper's 21/57 teeth) with time-varying mesh
stiffness and a tooth fault on the pinion; advances on motor_node's torque blocks.

Publishes the bearing-housing accelerations of both gears (gear/acceleration, WaveformBlock, m/s^2), the
shaft speed back to the motor (gear/shaft_speed), the ground truth (gear/fault_state, latched) and
/diagnostics.

Parameters: drivetrain (a packaged preset or a description file: the gear pair, its dynamics, the sensors,
the crack geometries; fixed at start); fault (healthy, root_fracture_1-4, flank_fracture_1-4,
interior_fatigue_1-2), changeable at runtime in one set (ros2 param set /gear_sim_node fault root_fracture_3);
fault_type and fault_stage read it back field by field (they follow fault; at start either fault or the two may
be given); load_torque [N m] on gear 2 and what it adds, load_ripple_amplitude [N m] at load_ripple_frequency
[Hz] and load_noise_std [N m] of bandwidth load_noise_bandwidth [Hz] (all changeable at runtime); noise_std
[m/s^2]; output_sample_rate [Hz], random_seed and stream_period [s] (the simulated time gathered into each
acceleration and key-phasor message; fixed at start). Also publishes the key-phasor (gear/keyphasor) and the
description simulated (gear/drivetrain, latched)."""

SILENCE_ERROR_AFTER = 2.0  # [s] wall time without a torque block before the gear node reports its peer lost
NOTICE_HOLD = 10.0  # [s] wall time a restart or a refused block stays in the diagnostics
STARTING = 1.0  # [s] of simulated time: silence before a run got this far is a WARN, after it an ERROR
# [s] wall time without a torque block after which the samples gathered for the next message go out as they are:
# a recorder then has every sample the gear pair simulated before its motor stopped or paused
HOLD_AT_MOST = 0.5
FAULT_TYPES = ", ".join(t.value for t in FaultType)


# the brake torque's fluctuation (drivetrain_model.parameters.LoadFluctuation): parameter, field, unit, meaning
LOAD_FLUCTUATION = (
    ("load_ripple_amplitude", "periodic_amplitude", "N m", "Amplitude of the periodic torque"),
    ("load_ripple_frequency", "periodic_frequency", "Hz", "Frequency of the periodic torque"),
    ("load_noise_std", "random_std", "N m", "Standard deviation of the band-limited random torque"),
    ("load_noise_bandwidth", "random_bandwidth", "Hz", "First-order corner of the random torque"),
)
LOAD_FLUCTUATION_LIMITS = {"periodic_amplitude": 2000.0, "periodic_frequency": 5000.0, "random_std": 2000.0,
                           "random_bandwidth": 5000.0}
FIELDS = ("fault_type", "fault_stage")  # the fault, field by field: they follow the fault parameter
FAULTS = ", ".join(fault.label for fault in ALL_FAULTS)


def fault_from(fault_type: str, stage: int) -> Fault:
    """The fault of a (fault_type, fault_stage) pair; ValueError names the allowed values."""
    try:
        kind = FaultType(fault_type)
    except ValueError:
        raise ValueError(f"fault_type must be one of {FAULT_TYPES}; got {fault_type!r}") from None
    return Fault(kind, 0 if kind is FaultType.HEALTHY else stage)


class GearSimNode(Node):
    def __init__(self):
        super().__init__("gear_sim_node")
        name = declare(self, "drivetrain", "paper", "The drivetrain: a packaged preset (paper, ...) or a "
                       "description file; gives the gear pair, its dynamics, the sensors and the crack geometries",
                       read_only=True)
        try:
            description = load_description(name)
        except DescriptionError as error:
            raise StartupRefused(error) from None
        self._config = config = description.drivetrain
        self._cracks = description.cracks
        sensor = description.sensor
        # The accelerometers must carry the inverter's upper line f_c + 3 f_1 at the rated supply frequency.
        highest_line = config.inverter.inverter_lines(config.inverter.rated_frequency)[1]
        stages = "; ".join(f"{t.value} {', '.join(map(str, s))}" for t, s in STAGES.items() if t is not
                           FaultType.HEALTHY)
        fault_type = declare(self, "fault_type", FaultType.HEALTHY.value, "The fault's type: healthy, "
                             "root_fracture (TRF), flank_fracture (TFF), interior_fatigue (TIFF); follows fault "
                             "at runtime", constraints="one of " + FAULT_TYPES)
        stage = declare(self, "fault_stage", 0, f"The fault's stage ({stages}; 0 while healthy); follows fault "
                        "at runtime", low=0, high=max(max(s) for s in STAGES.values()))
        try:
            by_fields = fault_from(fault_type, stage)
        except ValueError as error:
            raise StartupRefused(error) from None
        label = declare(self, "fault", by_fields.label, "Pinion tooth fault, type and stage in one: healthy or "
                        "<type>_<stage>; a set applies from the next block", constraints="one of " + FAULTS)
        load = declare(self, "load_torque", config.rated_load_torque, "Brake torque on gear 2 [N m] (default: "
                       "the motor's rated torque through the gear ratio); changes ramp at "
                       f"{config.dynamics.load_ramp:g} N m/s", low=0.0,
                       high=max(2000.0, 10.0 * config.rated_load_torque))
        rate = declare(self, "output_sample_rate", sensor.output_rate, "Accelerometer sample rate "
                       "[Hz], fixed at start", low=lowest_output_rate(highest_line),
                       high=config.integration_rate, read_only=True,
                       constraints=f"a divisor of the {config.integration_rate:g} Hz integration rate that "
                       f"carries {highest_line:g} Hz")
        noise = declare(self, "noise_std", sensor.noise_std, "Additive white sensor noise, standard deviation "
                        "[m/s^2]", low=0.0, high=1e4)
        seed = declare(self, "random_seed", sensor.seed, "Seed of the sensor noise", low=0, high=2**31 - 1,
                       read_only=True)
        period = declare(self, "stream_period", streams.STREAM_PERIOD, "Simulated time of samples gathered into "
                         "each gear/acceleration and gear/keyphasor message [s]; 0: one message per exchanged "
                         "block", low=0.0, high=1.0, read_only=True)
        fluctuation = config.load
        for name, field, unit, what in LOAD_FLUCTUATION:
            declare(self, name, getattr(fluctuation, field), f"{what} [{unit}] the brake torque adds to load_torque; "
                    "changeable at runtime", low=0.0, high=LOAD_FLUCTUATION_LIMITS[field])
        problem = output_rate_problem(config.integration_rate, rate, highest_line)
        if problem:
            raise StartupRefused(problem)
        try:
            fault = self._cracks.of(Fault.parse(label))
        except ValueError as error:
            raise StartupRefused(error) from None
        if by_fields != Fault() and self._cracks.of(by_fields) != fault:
            raise StartupRefused(f"fault {label} and fault_type {fault_type} / fault_stage {stage} disagree: give "
                                 "one of them")
        self.set_parameters([Parameter("fault_type", value=fault.type.value),
                             Parameter("fault_stage", value=fault.stage)])
        self._mirroring = False  # the node itself is bringing fault_type and fault_stage in line with fault
        self._exchange = GearExchange(config, fault, load, dataclasses.replace(
            sensor, output_rate=rate, noise_std=noise, seed=seed))
        self._batcher = streams.StreamBatcher.for_period(period, rate)
        self._accel_pub = self.create_publisher(WaveformBlock, topics.GEAR_ACCELERATION,
                                                topics.GRAPH_TOPICS[topics.GEAR_ACCELERATION].qos)
        self._keyphasor_pub = self.create_publisher(WaveformBlock, topics.GEAR_KEYPHASOR,
                                                    topics.GRAPH_TOPICS[topics.GEAR_KEYPHASOR].qos)
        self.create_publisher(String, topics.GEAR_DRIVETRAIN, topics.GRAPH_TOPICS[topics.GEAR_DRIVETRAIN].qos
                              ).publish(String(data=to_yaml(description)))
        self._answer_pub = self.create_publisher(WaveformBlock, topics.GEAR_SHAFT_SPEED,
                                                 topics.GRAPH_TOPICS[topics.GEAR_SHAFT_SPEED].qos)
        self._fault_pub = self.create_publisher(FaultState, topics.GEAR_FAULT_STATE,
                                                topics.GRAPH_TOPICS[topics.GEAR_FAULT_STATE].qos)
        self._diagnostics = DiagnosticsPublisher(self, "gear_pair")
        self.create_subscription(WaveformBlock, topics.MOTOR_TORQUE, self._on_torque,
                                 topics.GRAPH_TOPICS[topics.MOTOR_TORQUE].qos)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        self.create_timer(1.0, self._watchdog, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._compute_seconds = 0.0
        self._last_torque_wall: float | None = None
        self._reported_silence = False
        self._log_refusal = ProblemLog(self.get_logger().error)
        self._event: tuple[str, float] | None = None  # (text, wall time) of the last restart, join or refusal
        self._publish_fault_state(self._exchange.fault_state)
        self.get_logger().info(f"gear pair ready: {fault.label}, load {load:.1f} N m, "
                               f"{rate:g} Hz output; waiting for motor_node")

    def _publish_fault_state(self, state: AppliedFault) -> None:
        self._fault_pub.publish(streams.fault_state(state.fault.type.value, state.fault.stage, state.first_sample,
                                                    round(state.first_step / self._config.integration_rate * 1e9)))

    # -- exchange --------------------------------------------------------------------------------------
    def _on_torque(self, msg: WaveformBlock) -> None:
        try:
            block = from_msg(msg, expected_names=topics.TORQUE_CHANNELS)
            steps = block.samples.shape[0]
            started = time.perf_counter()
            step = self._exchange.on_torque(block.run_id, block.first_sample_index, block.samples[:, 0],
                                            block.sample_rate, received=time.monotonic(),
                                            ready=lambda answer: self._answer_at_once(answer, steps))
        except (MalformedWaveform, ExchangeError) as error:
            self._log_refusal(f"ignoring torque block: {error}", kind=str(error).split(":")[0])
            self._event = (f"refused: {error}", time.monotonic())
            return
        if step.simulated:
            self._compute_seconds += time.perf_counter() - started
            self._log_refusal.clear()
        if step.notice:
            self.get_logger().warning(step.notice)
            self._event = (step.notice, time.monotonic())
        if self._reported_silence:
            self.get_logger().info("motor_node is back: exchange resumed")
        self._last_torque_wall = time.monotonic()
        self._reported_silence = False
        self._publish_step(step, steps)

    def _answer_at_once(self, answer: ShaftAnswer, block_steps: int) -> None:
        """The answer to a block just simulated, sent before the accelerometers are sampled."""
        started = time.perf_counter()
        self._publish_answer(answer, block_steps)
        self._compute_seconds -= time.perf_counter() - started  # the exchange calls this within the model's time

    def _publish_answer(self, answer: ShaftAnswer, block_steps: int) -> None:
        self._answer_pub.publish(to_msg(Waveform(
            np.array([[answer.shaft.speed, answer.shaft.torque]]), self._config.integration_rate / block_steps,
            answer.block, topics.SHAFT_CHANNELS, ("rad/s", "N*m"),
            round(answer.end_step / self._config.integration_rate * 1e9), "pinion", answer.run)))

    def _publish_step(self, step: GearStep, block_steps: int) -> None:
        """A simulated block's answer went out from the exchange (``_publish_answer``); a repeat's goes here."""
        if step.fault_state is not None:
            self._publish_fault_state(step.fault_state)
        if step.answer is not None and not step.simulated:
            self._publish_answer(step.answer, block_steps)
        self._publish_samples(self._batcher.add(step.first_sample, self._exchange.run or 0, step.samples,
                                                step.keyphasor))

    def _publish_samples(self, batches: list[streams.Batch]) -> None:
        rate = self._exchange.sensor.output_rate
        for batch in batches:
            samples, keyphasor = batch.parts
            self._accel_pub.publish(streams.acceleration(samples, rate, batch.first_sample, batch.run))
            self._keyphasor_pub.publish(streams.keyphasor(keyphasor, rate, batch.first_sample, batch.run))

    # -- parameters ------------------------------------------------------------------------------------
    def _validate_parameters(self, params) -> SetParametersResult:
        values = {p.name: p.value for p in params}
        if "fault" in values:
            try:
                Fault.parse(values["fault"])
            except ValueError as error:
                return SetParametersResult(successful=False, reason=str(error))
        for name in FIELDS:
            # a field set to what it reads is no change (a dump loaded back sets them after fault)
            if name in values and not self._mirroring and values[name] != self.get_parameter(name).value:
                return SetParametersResult(successful=False, reason=(
                    f"{name} follows the fault parameter: set fault, type and stage in one (one of {FAULTS}), "
                    f"e.g. ros2 param set /gear_sim_node fault root_fracture_3"))
        if "load_torque" in values:
            try:
                check_load_torque(values["load_torque"])
            except ValueError as error:
                return SetParametersResult(successful=False, reason=str(error))
        if any(name in values for name, *_ in LOAD_FLUCTUATION):
            try:
                self._load_fluctuation(values)
            except ValueError as error:
                return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def _load_fluctuation(self, values: dict) -> LoadFluctuation:
        """The load fluctuation with ``values`` (parameter name -> value) over the parameters in force."""
        fields = {field: values[name] if name in values else self.get_parameter(name).value
                  for name, field, *_ in LOAD_FLUCTUATION}
        return dataclasses.replace(self._config.load, **fields)

    def _apply_parameters(self, params) -> None:
        names = {p.name for p in params}
        if "fault" in names and not self._mirroring:
            fault = self._cracks.of(Fault.parse(self.get_parameter("fault").value))
            if self._exchange.request_fault(fault):
                self.get_logger().info(f"fault set to {fault.label}: applies from the next block")
            self._mirroring = True
            try:
                self.set_parameters([Parameter("fault_type", value=fault.type.value),
                                     Parameter("fault_stage", value=fault.stage)])
            finally:
                self._mirroring = False
        if "load_torque" in names:
            self._exchange.set_load(self.get_parameter("load_torque").value)
        if "noise_std" in names:
            self._exchange.set_noise(self.get_parameter("noise_std").value)
        if any(name in names for name, *_ in LOAD_FLUCTUATION):
            self._exchange.set_load_fluctuation(self._load_fluctuation({}))

    # -- peers and status ------------------------------------------------------------------------------
    def _watchdog(self) -> None:
        state = self._exchange.fault_state
        values = {"fault_type": state.fault.type.value, "fault_stage": state.fault.stage,
                  "load_torque_n_m": self._exchange.load_torque, "simulated_time_s":
                  self._exchange.next_step / self._config.integration_rate, "model_compute_s": self._compute_seconds,
                  "next_sample_index": self._exchange.next_sample, "run_id": self._exchange.run or 0}
        if self._last_torque_wall is None:
            self._diagnostics.publish(OK, "waiting for motor_node", values)
            return
        now = time.monotonic()
        silent = now - self._last_torque_wall
        if silent > HOLD_AT_MOST:
            self._publish_samples(self._batcher.flush())
        recent = self._event is not None and now - self._event[1] < NOTICE_HOLD
        if silent > SILENCE_ERROR_AFTER:
            # blocks still coming, and refused, is not the same trouble as no blocks at all
            refusing = self._event is not None and self._event[0].startswith("refused") and (
                now - self._event[1] < SILENCE_ERROR_AFTER)
            text = (f"no torque block taken for {silent:.0f} s; the last one {self._event[0]}" if refusing else
                    f"motor_node silent for {silent:.0f} s; not advancing")
            # in a run's first simulated second a motor may still be compiling its kernels (a cold start)
            starting = not refusing and self._exchange.next_step < STARTING * self._config.integration_rate
            level, log = (WARN, self.get_logger().warning) if starting else (ERROR, self.get_logger().error)
            if not self._reported_silence or int(silent) % 10 == 0:
                log(text + (" (starting up?)" if starting else ""))
            self._reported_silence = True
            self._diagnostics.publish(level, text, values)
        elif recent:
            self._diagnostics.publish(WARN, self._event[0], values)
        else:
            self._diagnostics.publish(OK, "running", values)

    def destroy_node(self):
        self._publish_samples(self._batcher.flush())
        self.get_logger().info(f"simulated {self._exchange.next_step / self._config.integration_rate:.3f} s; model "
                               f"compute {self._compute_seconds:.3f} s")
        super().destroy_node()


def main(argv=None):
    return run_node(GearSimNode, DESCRIPTION, argv)
