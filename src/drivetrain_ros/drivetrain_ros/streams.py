"""The graph's measurement streams and ground truth as messages: one definition of their channels, units, frames
and stamps, for the nodes that publish them and for the fleet that writes the same streams into bags offline."""
from __future__ import annotations

import numpy as np
from drivetrain_interfaces.msg import FaultState

from . import topics
from .waveform import Waveform, to_msg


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
