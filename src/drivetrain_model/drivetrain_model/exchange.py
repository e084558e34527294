"""The lock-step exchange between the motor and the gear pair, as transport-free protocol objects.

The motor leads. It computes torque block n (integration steps n B ... n B + B - 1) from what the shaft did
over block n - 1 and waits for the answer to block n before it computes block n + 1. The gear side advances
the gear pair on each torque block and answers with the block's mean pinion speed and mesh torque. The same
two objects run in the node graph (the messages cross DDS) and in ``cosimulation.Cosimulation`` (a function
call), so both produce the same samples for the same run. Each side hands what the other waits for to a
``ready`` callback as soon as it exists (the motor its torque, the gear side its answer), before it samples its
sensors, so that a transport can send it while the sensors are sampled: the sensor work is off the exchange's
critical path.

Every block belongs to a run: the motor draws a run id (non-zero) when it starts, and every block and answer
of that run carries it, so that a restart is known for one and not guessed from the step index. A transport
may lose, repeat or delay messages, a stray publisher may send anything, and either side may restart. The
rules:
- the motor keeps the block it waits on (``MotorExchange.unanswered``) so that it can be sent again, and takes
  only the answer to that block of its own run;
- the gear side answers a repeat of the block it has just simulated with the same answer, without simulating
  it again, and ignores a stale copy of a block it has passed;
- a block of its run ahead of the expected one is refused: in lock-step the motor never skips a block, unless
  it took a stray answer, or the transport kept only the newer of two blocks; ``ADOPT_AFTER`` copies of it in
  a row (the motor resends it) mean the motor is there, and the gear pair follows it from rest at its step;
- a fresh gear side follows the first run it sees, from rest at that block's step (it joins a running motor);
- a block of another run is refused while the followed run is alive; ``ADOPT_AFTER`` copies of one such
  block in a row, ``COPY_SPACING`` apart, with none of the followed run in between (a motor resends its
  unanswered block every 0.2 s) mean the followed motor is gone and another one runs: the gear side follows
  the new run, from rest at its step (0 for a motor restart);
- run id 0, a negative step or one beyond ``MAX_SIMULATED_SECONDS`` belong to no run and are refused;
- a fault requested between blocks applies from the next block's first step (also after a restart); the fault
  state then names the first accelerometer sample it applies to.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .drivetrain import ACCELERATION_CHANNELS, BlockOutput, GearPair
from .faults import Fault
from .induction_motor import MotorModel, ShaftMeasurement
from .parameters import CurrentSensorParameters, DrivetrainConfig, LoadFluctuation, SensorParameters
from .sensor import CurrentProbes, SensorChain


class ExchangeError(ValueError):
    """A block the protocol cannot take; the text says why."""


ADOPT_AFTER = 5  # copies of a misfit block in a row, none that fits between them, after which the gear side follows it
COPY_SPACING = 0.1  # [s] copies closer than this count as one (the motor resends every 0.2 s; a flood is not that)
MAX_SIMULATED_SECONDS = 1e8  # [s] (three years) the longest run; its nanosecond stamps fit an int64 easily
# [-] torque blocks beyond this many times the motor's rated torque are refused: an induction motor's breakdown
# torque is 2-3 times its rated one and a direct-on-line start's transients stay under 10; a stray block of 1e12 N m
# made the gear pair's state NaN for good, every later block with it
MAX_TORQUE_RATIO = 100.0
# [-] answers whose shaft speed is beyond this many times the top synchronous speed (the inverter's highest
# frequency) are refused: the pinion shaft carries the rotor, which the supply never drives that fast; an answer's
# mesh torque is held to MAX_TORQUE_RATIO like a torque block (a stray answer of 1e12 N m would make the motor's
# speed prediction, and every later block, NaN)
MAX_SPEED_RATIO = 10.0


def decimated(first_step: int, values: np.ndarray, every: int) -> tuple[int, np.ndarray]:
    """Per-step ``values`` from integration step ``first_step`` decimated by ``every`` on the global step index:
    the values at the steps whose (index + 1) is a multiple of ``every``, and the index of the first of them in
    the decimated stream (so that blocks of any length and start make one gap-free stream)."""
    offset = (-first_step - 1) % every
    return (first_step + offset + 1) // every, values[offset::every]


@dataclass(frozen=True)
class TorqueBlock:
    """Motor to gear side: the electromagnetic torque of one block."""

    run: int  # the motor run's id
    first_step: int  # integration step of torque[0]
    torque: np.ndarray  # [N m] per integration step
    speed: np.ndarray  # [rad/s] the shaft speed at the end of each step, as the motor predicts it
    currents: np.ndarray  # (m, 3) [A] the current probes' samples of phases a, b, c over the block; m may be 0
    first_current_sample: int  # current stream index of currents[0]

    @property
    def index(self) -> int:
        return self.first_step // self.torque.shape[0]

    def speed_samples(self, every: int) -> tuple[int, np.ndarray]:
        """The shaft speed decimated by ``every``: the samples at the steps whose (global index + 1) is a
        multiple of ``every``, and the index of the first of them in the decimated stream."""
        return decimated(self.first_step, self.speed, every)


@dataclass(frozen=True)
class ShaftAnswer:
    """Gear side to motor: what the shaft did over one torque block."""

    run: int  # the id of the run the answered block belongs to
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
    keyphasor: np.ndarray  # (m,) the once-per-revolution pulse at the same instants [1 high, 0 low]
    fine: BlockOutput | None  # the integration-step outputs; None unless the block was simulated
    fault_state: AppliedFault | None = None  # a new fault state (restart or a fault applied), to announce
    notice: str = ""  # a restart or a join, in words

    @property
    def simulated(self) -> bool:
        return self.fine is not None


def _nothing_sampled(first_sample: int) -> tuple:
    """The samples, first sample and key-phasor of a block that was not simulated (none)."""
    return np.empty((0, len(ACCELERATION_CHANNELS))), first_sample, np.empty(0), None


TorqueReady = Callable[[int, int, np.ndarray], None]  # (run, first step, torque per step) of a block just computed
AnswerReady = Callable[[ShaftAnswer], None]  # the answer to a block just simulated


class MotorExchange:
    """The motor's side: one block in flight, the next computed from its answer."""

    def __init__(self, model: MotorModel, block_steps: int, run: int,
                 probes: CurrentSensorParameters = CurrentSensorParameters()):
        """ValueError for a block, a run id or current probes that cannot be."""
        if block_steps < 1:
            raise ValueError(f"a block holds at least one step, got {block_steps}")
        if run <= 0:
            raise ValueError(f"a run id is a positive integer, got {run}")
        self.model, self.block_steps, self.run = model, block_steps, run
        self.probes = CurrentProbes(1.0 / model.dt, probes)
        self._next_current_sample = 0
        self.unanswered: TorqueBlock | None = None

    @property
    def block(self) -> int:
        """Index of the block in flight (or the next to be computed)."""
        return self.model.step_index // self.block_steps - (self.unanswered is not None)

    def start(self, ready: TorqueReady | None = None) -> TorqueBlock:
        """Block 0, from a shaft at rest; ``ready`` as for ``on_answer``."""
        if self.model.step_index != 0:
            raise ExchangeError("the run has started already")
        return self._compute(None, ready)

    def on_answer(self, answer: ShaftAnswer, ready: TorqueReady | None = None) -> TorqueBlock | None:
        """The next block if ``answer`` answers the block in flight; None for any other answer (a repeat, or
        an answer to another run); ExchangeError for an answer to it that no gear pair gives (the motor keeps
        waiting: its resend brings the real answer again). ``ready(run, first_step, torque)`` gets the block's
        torque before the current probes are sampled."""
        if self.unanswered is None or answer.run != self.run or answer.block != self.unanswered.index:
            return None
        motor, inverter = self.model.motor, self.model.inverter
        top_speed = MAX_SPEED_RATIO * 2.0 * np.pi * inverter.max_frequency / motor.pole_pairs
        top_torque = MAX_TORQUE_RATIO * motor.rated_torque
        if not (abs(answer.shaft.speed) <= top_speed and abs(answer.shaft.torque) <= top_torque):
            raise ExchangeError(f"an answer to block {answer.block} of {answer.shaft.speed:.4g} rad/s and "
                                f"{answer.shaft.torque:.4g} N m, beyond {top_speed:.4g} rad/s ({MAX_SPEED_RATIO:g} "
                                f"times the top synchronous speed) or {top_torque:.4g} N m ({MAX_TORQUE_RATIO:g} "
                                "times the motor's rated torque): no gear pair gives that")
        return self._compute(answer.shaft, ready)

    def _compute(self, shaft: ShaftMeasurement | None, ready: TorqueReady | None) -> TorqueBlock:
        first = self.model.step_index
        out = self.model.advance(self.block_steps, shaft)
        if ready is not None:
            ready(self.run, first, out.torque)
        currents = self.probes.process(out.stator_currents)
        self.unanswered = TorqueBlock(self.run, first, out.torque, out.speed, currents, self._next_current_sample)
        self._next_current_sample += currents.shape[0]
        return self.unanswered


class GearExchange:
    """The gear side: the gear pair and its accelerometers, advanced on the motor's torque blocks."""

    def __init__(self, config: DrivetrainConfig = DrivetrainConfig(), fault: Fault = Fault(),
                 load_torque: float | None = None, sensor: SensorParameters = SensorParameters()):
        self.config, self.sensor = config, sensor
        self._fault, self._pending = fault, None
        self._load = load_torque  # None: GearPair's rated load
        self._load_fluctuation = config.load
        self._noise = sensor.noise_std
        self._run: int | None = None
        # (run, first step, copies in a row, when the last counted one came) of a misfit block
        self._other_run: tuple[int, int, int, float | None] | None = None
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

    def set_load_fluctuation(self, fluctuation: LoadFluctuation) -> None:
        """What the brake torque adds to its setpoint (periodic, random), from the next block on."""
        self.gears.set_load_fluctuation(fluctuation)
        self._load_fluctuation = fluctuation

    def set_noise(self, noise_std: float) -> None:
        """Sensor noise standard deviation [m/s^2], from the next block on."""
        self._sensors.set_noise(noise_std)
        self._noise = noise_std

    @property
    def run(self) -> int | None:
        """The id of the run followed; None before the first block."""
        return self._run

    def on_torque(self, run: int, first_step: int, torque: np.ndarray, sample_rate: float | None = None,
                  received: float | None = None, ready: AnswerReady | None = None) -> GearStep:
        """Take one torque block of run ``run`` (one value per integration step from ``first_step``); raise
        ExchangeError for a block this gear pair cannot take. ``received`` [s, any monotonic clock] spaces the
        copies of a misfit block (None: every copy counts). ``ready`` gets the answer to a block simulated now
        before the accelerometers are sampled (a repeat's answer is only in the step)."""
        n = torque.shape[0]
        if n == 0:
            raise ExchangeError("a torque block holds at least one step")
        if sample_rate is not None and sample_rate != self.config.integration_rate:
            raise ExchangeError(f"torque block at {sample_rate:g} Hz, this gear model integrates at "
                                f"{self.config.integration_rate:g} Hz")
        if run <= 0:
            raise ExchangeError(f"a torque block of run id {run} belongs to no motor run")
        if first_step < 0:
            raise ExchangeError(f"a torque block starts at a step >= 0, got {first_step}")
        if first_step + n > MAX_SIMULATED_SECONDS * self.config.integration_rate:
            raise ExchangeError(f"a torque block at step {first_step} lies beyond the longest run "
                                f"({MAX_SIMULATED_SECONDS:g} s of simulated time)")
        limit = MAX_TORQUE_RATIO * self.config.motor.rated_torque
        if not np.all(np.abs(torque) <= limit):
            raise ExchangeError(f"a torque block reaching {np.abs(torque).max():.3g} N m, beyond {limit:.4g} N m "
                                f"({MAX_TORQUE_RATIO:g} times the motor's rated torque): no motor gives that")
        notice = ""
        if run != self._run:
            gone = ""
            if self._run is not None:
                copies = self._count_copies(run, first_step, received)
                if copies < ADOPT_AFTER:
                    raise ExchangeError(f"a torque block of run {run} while following run {self._run}: refused "
                                        f"({copies} in a row; after {ADOPT_AFTER} copies of it with none of run "
                                        f"{self._run} between them the gear pair follows run {run})")
                gone = f"run {self._run} is gone; "
            if first_step == 0:
                notice = f"{gone}motor_node started run {run}: the gear pair starts from rest at t = 0" if gone else ""
            else:
                notice = (f"{gone}joining run {run} of a running motor at step {first_step}: the gear pair starts "
                          "from rest there")
            self._restart(first_step)
            self._run = run
        elif first_step > self._next_step:
            copies = self._count_copies(run, first_step, received)
            if copies < ADOPT_AFTER:
                raise ExchangeError(f"a torque block of run {run} at step {first_step}, ahead of the expected step "
                                    f"{self._next_step}: refused ({copies} in a row; in lock-step the motor never "
                                    f"skips a block, so only after {ADOPT_AFTER} copies of it does the gear pair "
                                    "follow it)")
            notice = (f"the motor of run {run} is at step {first_step}, ahead of the expected {self._next_step}: the "
                      "gear pair follows it from rest there")
            self._restart(first_step)
        self._other_run = None
        if self._last_answer is not None and first_step == self._last_answer.end_step - n:
            return GearStep(self._last_answer, *_nothing_sampled(self._next_sample))
        if first_step < self._next_step:
            return GearStep(None, *_nothing_sampled(self._next_sample))
        announce = self._state if notice else None
        if self._pending is not None:
            self._fault, self._pending = self._pending, None
            self.gears.set_fault(self._fault)
            self._state = announce = AppliedFault(self._fault, self._next_sample, first_step)
        fine = self.gears.advance(torque)
        self._next_step = first_step + n
        self._last_answer = ShaftAnswer(run, first_step // n, self._next_step,
                                        fine.shaft_measurement(self.config.pair.pinion.base_radius))
        if ready is not None:
            ready(self._last_answer)
        samples, keyphasor = self._sensors.process(fine.accelerations, fine.bearing_forces, fine.pinion_angle)
        first_sample = self._next_sample
        self._next_sample += samples.shape[0]
        return GearStep(self._last_answer, samples, first_sample, keyphasor, fine, announce, notice)

    def _count_copies(self, run: int, first_step: int, received: float | None) -> int:
        """How many copies of this misfit block have come in a row, none that fits between them, each at least
        COPY_SPACING after the one counted before it."""
        if self._other_run is not None and self._other_run[:2] == (run, first_step):
            count, last = self._other_run[2:]
            if received is None or last is None or received - last >= COPY_SPACING:
                count, last = count + 1, received
        else:
            count, last = 1, received
        self._other_run = (run, first_step, count, last)
        return count

    def _restart(self, first_step: int) -> None:
        """A fresh gear pair at rest, joining the run at ``first_step``, with the fault asked for last."""
        self._fault, self._pending = self.fault, None
        self.gears = GearPair(dataclasses.replace(self.config, load=self._load_fluctuation), self._fault, self._load)
        self.gears.step_index = first_step
        self._sensors = SensorChain(self.config.integration_rate,
                                    dataclasses.replace(self.sensor, noise_std=self._noise), len(ACCELERATION_CHANNELS))
        self._next_step = first_step
        self._next_sample = first_step // self._sensors.decimation
        self._last_answer: ShaftAnswer | None = None
        self._state = AppliedFault(self._fault, self._next_sample, first_step)
