"""The graph's measurement streams and ground truth as messages: one definition of their channels, units, frames
and stamps, for the nodes that publish them and for the fleet that writes the same streams into bags offline."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from drivetrain_interfaces.msg import FaultState

from . import topics
from .waveform import Waveform, to_msg


# [s] of simulated time per message of a sample stream (accelerations, key-phasor, stator currents, rotor
# speed): a publish to a subscriber in another process costs about the same CPU whatever its size, and in the
# lock-step graph that CPU is taken from the exchange's critical path; 20 ms is four 5 ms exchange blocks and
# is still short beside the detector's 0.5 s hop.
STREAM_PERIOD = 0.02


@dataclass(frozen=True)
class Batch:
    """Samples of one or more streams that share their sample indices, ready to go out as one message each."""

    first_sample: int  # stream index of the first row of every part
    run: int
    parts: tuple[np.ndarray, ...]  # each (m, ...): m rows, the same m in every part


class StreamBatcher:
    """Blocks of samples gathered into messages that end on whole multiples of ``samples_per_message`` in the
    stream's index (messages of one stream line up whatever block size or joining step produced them).

    A message never spans a gap in the indices or a change of run: what is held goes out first, on its own.
    ``samples_per_message`` 1 passes every block on as it comes."""

    def __init__(self, samples_per_message: int):
        if samples_per_message < 1:
            raise ValueError(f"a message holds at least one sample, got {samples_per_message}")
        self.samples_per_message = samples_per_message
        self._held: list[tuple[np.ndarray, ...]] = []
        self._first = 0  # stream index of the first sample held
        self._end = 0  # the index after the last sample held
        self._run = 0

    @classmethod
    def for_period(cls, period: float, rate: float) -> "StreamBatcher":
        """Messages of ``period`` [s] of a stream sampled at ``rate`` [Hz] (at least one sample each)."""
        return cls(max(1, int(round(period * rate))))

    def add(self, first_sample: int, run: int, *parts: np.ndarray) -> list[Batch]:
        """Take a block starting at stream index ``first_sample``; returns the messages now complete (0-2)."""
        ready = []
        if self._held and (first_sample != self._end or run != self._run):
            ready.extend(self.flush())
        if not parts[0].shape[0]:
            return ready
        if not self._held:
            self._first, self._run = first_sample, run
        self._held.append(parts)
        self._end = first_sample + parts[0].shape[0]
        boundary = self._end - self._end % self.samples_per_message
        if boundary > self._first:
            joined = self._joined()
            cut = boundary - self._first
            ready.append(Batch(self._first, run, tuple(part[:cut] for part in joined)))
            rest = tuple(part[cut:] for part in joined)
            self._held = [rest] if rest[0].shape[0] else []
            self._first = boundary
        return ready

    def flush(self) -> list[Batch]:
        """What is held, as one message (none if nothing is): at a gap, a new run or shutdown."""
        if not self._held:
            return []
        batch = Batch(self._first, self._run, self._joined())
        self._held = []
        return [batch]

    def _joined(self) -> tuple[np.ndarray, ...]:
        if len(self._held) == 1:
            return self._held[0]
        return tuple(np.concatenate(column) for column in zip(*self._held))


def _stamp_ns(first_sample: int, rate: float) -> int:
    return round(first_sample / rate * 1e9)


def acceleration(samples: np.ndarray, rate: float, first_sample: int, run: int):
    """gear/acceleration: (m, 4) samples [m/s^2] from stream index ``first_sample``."""
    return to_msg(Waveform(samples, rate, first_sample, topics.ACCELERATION_CHANNELS, ("m/s^2",) * 4,
                           _stamp_ns(first_sample, rate), "gearbox", run))


def keyphasor(pulses: np.ndarray, rate: float, first_sample: int, run: int):
    """gear/keyphasor: (m,) pulse samples [1 high, 0 low] at the accelerometers' instants."""
    return to_msg(Waveform(pulses[:, None], rate, first_sample, topics.KEYPHASOR_CHANNELS, ("1",),
                           _stamp_ns(first_sample, rate), "pinion", run))


def rotor_speed(speed: np.ndarray, rate: float, first_sample: int, run: int):
    """motor/speed: (m,) rotor speed samples [rad/s]."""
    return to_msg(Waveform(speed[:, None], rate, first_sample, topics.SPEED_CHANNELS, ("rad/s",),
                           _stamp_ns(first_sample, rate), "motor_shaft", run))


def stator_current(currents: np.ndarray, rate: float, first_sample: int, run: int):
    """motor/current: (m, 3) phase current samples a, b, c [A] from stream index ``first_sample``."""
    return to_msg(Waveform(currents, rate, first_sample, topics.CURRENT_CHANNELS, ("A",) * 3,
                           _stamp_ns(first_sample, rate), "motor_stator", run))


def fault_state(fault_type: str, stage: int, first_sample: int, stamp_ns: int) -> FaultState:
    """gear/fault_state: the fault simulated from accelerometer sample ``first_sample`` on."""
    msg = FaultState(fault_type=fault_type, stage=stage, first_sample_index=first_sample)
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    msg.header.frame_id = "pinion"
    return msg
