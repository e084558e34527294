"""The lock-step exchange between the motor and the gear pair, as transport-free protocol objects.

The motor leads. It computes torque block n (integration steps n B ... n B + B - 1) from what the shaft did
over block n - 1 and waits for the answer to block n before it computes block n + 1. The gear side advances
the gear pair on each torque block and answers with the block's mean pinion speed and mesh torque. The same
two objects run in the node graph (the messages cross DDS) and in ``cosimulation.Cosimulation`` (a function
call), so both produce the same samples for the same run.

A transport may lose, repeat or delay messages, and either side may restart. The rules:
- the motor keeps the block it waits on (``MotorExchange.unanswered``) so that it can be sent again, and takes
  only the answer to that block;
- the gear side answers a repeat of the block it has just simulated with the same answer, without simulating
  it again, and ignores a stale copy of a block it has passed;
- a block that starts at step 0 while the gear side expects a later one means the motor restarted: the gear
  pair restarts from rest;
- a block ahead of the expected one means the gear side joins a running motor: the gear pair starts from rest
  at that step;
- a fault requested between blocks applies from the next block's first step (also after a restart); the fault
  state then names the first accelerometer sample it applies to.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .accelerometer import Accelerometer
from .drivetrain import ACCELERATION_CHANNELS, BlockOutput, GearPair
from .faults import Fault
from .induction_motor import MotorModel, ShaftMeasurement
from .parameters import DrivetrainConfig, SensorParameters


class ExchangeError(ValueError):
    """A block the protocol cannot take; the text says why."""


@dataclass(frozen=True)
class TorqueBlock:
    """Motor to gear side: the electromagnetic torque of one block."""

    first_step: int  # integration step of torque[0]
    torque: np.ndarray  # [N m] per integration step
    speed: np.ndarray  # [rad/s] the shaft speed at the end of each step, as the motor predicts it

    @property
    def index(self) -> int:
        return self.first_step // self.torque.shape[0]

    def speed_samples(self, every: int) -> tuple[int, np.ndarray]:
        """The shaft speed decimated by ``every``: the samples at the steps whose (global index + 1) is a
        multiple of ``every``, and the index of the first of them in the decimated stream."""
        offset = (-self.first_step - 1) % every
        return (self.first_step + offset + 1) // every, self.speed[offset::every]


@dataclass(frozen=True)
class ShaftAnswer:
    """Gear side to motor: what the shaft did over one torque block."""

    block: int  # the answered block's index
    end_step: int  # the integration step after the block's last
    shaft: ShaftMeasurement


@dataclass(frozen=True)
class AppliedFault:
    """The fault the gear pair is simulated with, from which accelerometer sample and integration step on."""

    fault: Fault
    first_sample: int
    first_step: int


@dataclass(frozen=True)
class GearStep:
    """What the gear side did with one torque block."""

    answer: ShaftAnswer | None  # to send to the motor; None for a stale block
    samples: np.ndarray  # (m, 4) accelerometer samples in ACCELERATION_CHANNELS order [m/s^2]; m may be 0
    first_sample: int  # accelerometer stream index of samples[0]
    fine: BlockOutput | None  # the integration-step outputs; None unless the block was simulated
    fault_state: AppliedFault | None = None  # a new fault state (restart or a fault applied), to announce
    notice: str = ""  # a restart or a join, in words

    @property
    def simulated(self) -> bool:
        return self.fine is not None


class MotorExchange:
    """The motor's side: one block in flight, the next computed from its answer."""

    def __init__(self, model: MotorModel, block_steps: int):
        if block_steps < 1:
            raise ValueError(f"a block holds at least one step, got {block_steps}")
        self.model, self.block_steps = model, block_steps
        self.unanswered: TorqueBlock | None = None

    @property
    def block(self) -> int:
        """Index of the block in flight (or the next to be computed)."""
        return self.model.step_index // self.block_steps - (self.unanswered is not None)

    def start(self) -> TorqueBlock:
        """Block 0, from a shaft at rest."""
        if self.model.step_index != 0:
            raise ExchangeError("the run has started already")
        return self._compute(None)

    def on_answer(self, answer: ShaftAnswer) -> TorqueBlock | None:
        """The next block if ``answer`` answers the block in flight; None for any other answer (a repeat, or
        an answer to an earlier run)."""
        if self.unanswered is None or answer.block != self.unanswered.index:
            return None
        return self._compute(answer.shaft)

    def _compute(self, shaft: ShaftMeasurement | None) -> TorqueBlock:
        first = self.model.step_index
        out = self.model.advance(self.block_steps, shaft)
        self.unanswered = TorqueBlock(first, out.torque, out.speed)
        return self.unanswered


class GearExchange:
    """The gear side: the gear pair and its accelerometers, advanced on the motor's torque blocks."""

    def __init__(self, config: DrivetrainConfig = DrivetrainConfig(), fault: Fault = Fault(),
                 load_torque: float | None = None, sensor: SensorParameters = SensorParameters()):
        self.config, self.sensor = config, sensor
        self._fault, self._pending = fault, None
        self._load = load_torque  # None: GearPair's rated load
        self._noise = sensor.noise_std
        self._restart(0)

    @property
    def fault(self) -> Fault:
        """The fault of the next block: a requested one, else the one simulated now."""
        return self._pending or self._fault

    @property
    def fault_state(self) -> AppliedFault:
        """The fault simulated now, and since when."""
        return self._state

    @property
    def next_step(self) -> int:
        return self._next_step

    @property
    def next_sample(self) -> int:
        return self._next_sample

    @property
    def load_torque(self) -> float:
        """The present brake torque on gear 2 [N m] (it ramps to its setpoint)."""
        return self.gears.load_torque

    def request_fault(self, fault: Fault) -> bool:
        """Simulate ``fault`` from the next block on; False if that is already so."""
        if fault == self.fault:
            return False
        self._pending = None if fault == self._fault else fault
        return True

    def set_load(self, torque: float) -> None:
        """Brake torque setpoint on gear 2 [N m]; the load ramps to it from the next block on."""
        self.gears.set_load(torque)
        self._load = torque

    def set_noise(self, noise_std: float) -> None:
        """Sensor noise standard deviation [m/s^2], from the next block on."""
        if noise_std < 0:
            raise ValueError(f"sensor noise must be a non-negative standard deviation, got {noise_std}")
        self._noise = self._accelerometer.noise_std = noise_std

    def on_torque(self, first_step: int, torque: np.ndarray, sample_rate: float | None = None) -> GearStep:
        """Take one torque block (one value per integration step from ``first_step``); raise ExchangeError for
        a block this gear pair cannot take."""
        n = torque.shape[0]
        if n == 0:
            raise ExchangeError("a torque block holds at least one step")
        if sample_rate is not None and sample_rate != self.config.integration_rate:
            raise ExchangeError(f"torque block at {sample_rate:g} Hz, this gear model integrates at "
                                f"{self.config.integration_rate:g} Hz")
        if first_step < 0:
            raise ExchangeError(f"a torque block starts at a step >= 0, got {first_step}")
        if self._last_answer is not None and first_step == self._last_answer.end_step - n:
            return GearStep(self._last_answer, np.empty((0, len(ACCELERATION_CHANNELS))), self._next_sample, None)
        notice = ""
        if first_step != self._next_step:
            if first_step == 0:
                notice = "motor_node restarted its run: restarting the gear pair from rest at t = 0"
            elif first_step < self._next_step:
                return GearStep(None, np.empty((0, len(ACCELERATION_CHANNELS))), self._next_sample, None)
            else:
                notice = (f"joining a running motor at step {first_step} (expected {self._next_step}): the gear "
                          "pair starts from rest there")
            self._restart(first_step)
        announce = self._state if notice else None
        if self._pending is not None:
            self._fault, self._pending = self._pending, None
            self.gears.set_fault(self._fault)
            self._state = announce = AppliedFault(self._fault, self._next_sample, first_step)
        fine = self.gears.advance(torque)
        samples = self._accelerometer.process(fine.accelerations)
        first_sample = self._next_sample
        self._next_step = first_step + n
        self._next_sample += samples.shape[0]
        self._last_answer = ShaftAnswer(first_step // n, self._next_step,
                                        fine.shaft_measurement(self.config.pair.pinion.base_radius))
        return GearStep(self._last_answer, samples, first_sample, fine, announce, notice)

    def _restart(self, first_step: int) -> None:
        """A fresh gear pair at rest, joining the run at ``first_step``, with the fault asked for last."""
        self._fault, self._pending = self.fault, None
        self.gears = GearPair(self.config, self._fault, self._load)
        self.gears.step_index = first_step
        self._accelerometer = Accelerometer(self.config.integration_rate, self.sensor.output_rate,
                                            len(ACCELERATION_CHANNELS), self._noise, self.sensor.seed)
        self._next_step = first_step
        self._next_sample = first_step // self._accelerometer.decimation
        self._last_answer: ShaftAnswer | None = None
        self._state = AppliedFault(self._fault, self._next_sample, first_step)
