"""The vibration's lag behind the speed stream: found from windows of a machine whose speed changes, taken into
the order tracking, kept with the machine's baseline."""
import math

import numpy as np
import pytest

from drivetrain_ros.waveform import Waveform
from fault_detector_node.analysis import AnalysisSettings
from fault_detector_node.baseline import MachineBaseline
from fault_detector_node.classifier import FaultClassifier
from fault_detector_node.monitor import SpeedHistory, WindowMonitor
from fault_detector_node.order_tracking import angle_grid
from fault_detector_node.stream_lag import MAX_LAG, RawWindow, learn_lag, synchronous_share

RATE = 20000.0
SPEED_RATE = 1000.0
ZP, ZW = 21, 57
SETTINGS = AnalysisSettings()


def shaft_angle_at(t: np.ndarray, mean: float, swing: float, period: float) -> np.ndarray:
    """[rad] of a pinion whose frequency is mean (1 + swing sin(2 pi t / period)) [Hz]."""
    return 2 * math.pi * (mean * t - mean * swing * period / (2 * math.pi) * (np.cos(2 * math.pi * t / period) - 1))


def speed_at(t: np.ndarray, mean: float, swing: float, period: float) -> np.ndarray:
    return 2 * math.pi * mean * (1 + swing * np.sin(2 * math.pi * t / period))


class Machine:
    """A pinion's mesh harmonics and sidebands and a wheel's pitch-error orders, heard ``lag`` [s] after the
    shafts turn, while the speed swings by ``swing`` about ``mean`` [Hz] (the 60-50-60 Hz sweep's 5 % a window at
    swing 0.1 and period 8 s)."""

    def __init__(self, lag: float, mean: float = 27.0, swing: float = 0.1, period: float = 8.0, seed: int = 0):
        rng = np.random.default_rng(seed)
        self.lag, self.shape = lag, (mean, swing, period)
        mesh = ZP * np.arange(1, 7)
        self.pinion = np.r_[mesh, rng.choice(np.setdiff1d(np.arange(1, 150), mesh), 30, replace=False)]
        self.pinion_amplitude = np.r_[1.0 / np.arange(1, 7), rng.uniform(0.02, 0.1, 30)]
        self.wheel = rng.choice(np.arange(1, 400), 120, replace=False)  # in wheel orders: up to 147 pinion orders
        self.wheel_amplitude = rng.uniform(0.05, 0.3, 120)
        self.phases = rng.uniform(0, 2 * math.pi, (2, 120))

    def samples(self, start: float, seconds: float) -> np.ndarray:
        t = start + np.arange(int(round(seconds * RATE))) / RATE
        out = np.empty_like(t)
        for part in range(0, t.shape[0], 4000):
            theta = shaft_angle_at(t[part:part + 4000] - self.lag, *self.shape)[:, None]
            out[part:part + 4000] = (
                np.cos(theta * self.pinion + self.phases[0, :self.pinion.shape[0]]) @ self.pinion_amplitude
                + np.cos(theta * ZP / ZW * self.wheel + self.phases[1]) @ self.wheel_amplitude)
        return out

    def speed(self, start: float, end: float) -> tuple[np.ndarray, np.ndarray]:
        times = np.arange(math.floor(start * SPEED_RATE), math.ceil(end * SPEED_RATE) + 1) / SPEED_RATE
        return times, speed_at(times, *self.shape)

    def window(self, start: float) -> RawWindow:
        return RawWindow(self.samples(start, 1.0), start, *self.speed(start - MAX_LAG, start + 1.0 + MAX_LAG))


# [s] between the grid's points, and next to its ends
@pytest.mark.parametrize("lag", [2.3e-3, -3.6e-3, 6.6e-3, -6.6e-3])
def test_the_lag_is_found_where_the_windows_are_most_synchronous(lag):
    machine = Machine(lag)
    windows = [machine.window(start) for start in np.arange(0.0, 6.0, 0.5)]
    assert learn_lag(windows, RATE, SETTINGS) == pytest.approx(lag, abs=0.05e-3)  # 0.01 ms off, measured
    # where the speed changes fastest (from 4 s) the true lag makes the window synchronous, the speed stream's own
    # instants smear it
    assert synchronous_share(windows[8], lag, RATE, SETTINGS) > 0.99
    assert synchronous_share(windows[8], 0.0, RATE, SETTINGS) < 0.8


@pytest.mark.parametrize("lag", [9.5e-3, -9.5e-3])
def test_a_lag_beyond_the_searched_range_is_its_end(lag):
    machine = Machine(lag)
    windows = [machine.window(start) for start in np.arange(0.0, 6.0, 0.5)]
    assert learn_lag(windows, RATE, SETTINGS) == math.copysign(MAX_LAG, lag)


def test_the_synchronous_share_is_the_vibration_s_not_its_size_or_offset():
    window = Machine(2.3e-3).window(4.0)
    share = synchronous_share(window, 1.0e-3, RATE, SETTINGS)
    for changed in (10.0 * window.samples, 0.01 * window.samples, window.samples + 5.0):
        assert synchronous_share(RawWindow(changed, window.start, window.speed_times, window.speeds), 1.0e-3, RATE,
                                 SETTINGS) == pytest.approx(share, abs=1e-9)
    silent = RawWindow(np.zeros_like(window.samples), window.start, window.speed_times, window.speeds)
    assert synchronous_share(silent, 1.0e-3, RATE, SETTINGS) == 0.0


def test_no_lag_is_told_from_a_steady_speed_or_from_no_usable_window():
    steady = Machine(2.0e-3, swing=0.0)
    assert learn_lag([steady.window(start) for start in (0.0, 0.5, 1.0)], RATE, SETTINGS) == 0.0
    assert learn_lag([], RATE, SETTINGS) == 0.0
    standing = RawWindow(np.ones(20000), 0.0, np.arange(0.0, 1.02, 0.001), np.zeros(1020))
    assert learn_lag([standing], RATE, SETTINGS) == 0.0
    # windows the shaft does not turn forward over are left out, wherever they lie among the usable
    moving = Machine(2.3e-3)
    assert learn_lag([standing] * 3 + [moving.window(4.0)], RATE, SETTINGS) == pytest.approx(2.3e-3, abs=0.05e-3)


def test_the_order_tracking_takes_the_angle_the_lag_earlier():
    machine = Machine(1.5e-3)
    start, n = 2.0, 20000
    times, speeds = machine.speed(start - MAX_LAG, start + 1.0 + MAX_LAG)
    grid = angle_grid(n, RATE, start, times, speeds, machine.lag)
    earlier = angle_grid(n, RATE, start - machine.lag, times, speeds)  # the same instants, as the shaft turned
    assert np.allclose(grid.index + grid.offset, earlier.index + earlier.offset, atol=1e-6)
    assert grid.mean_frequency == pytest.approx(earlier.mean_frequency, rel=1e-12)


def test_a_saved_baseline_keeps_its_lag_and_refuses_one_out_of_range():
    from fault_detector_node.analysis import Baseline
    phase = Baseline(1.0, 1.0, 1.0, 1.0, 3)
    assert MachineBaseline.from_dict(MachineBaseline(phase, speed_lag=2.4e-3).to_dict()).speed_lag == 2.4e-3
    assert "speed_lag" not in MachineBaseline(phase).to_dict()  # a baseline saved before lags were learnt reads 0
    assert MachineBaseline.from_dict(MachineBaseline(phase).to_dict()).speed_lag == 0.0
    for bad in (0.5, -0.01, float("nan"), "2 ms", True, None):
        with pytest.raises(ValueError, match="^the baseline's speed_lag .* is not a lag of at most 0.008 s either"):
            MachineBaseline.from_dict(dict(MachineBaseline(phase).to_dict(), speed_lag=bad))


def test_declaring_a_machine_healthy_learns_its_lag_and_takes_every_later_window_at_it():
    machine = Machine(2.3e-3)
    monitor = WindowMonitor(1.0, 0.5, "pinion_accel_y", SETTINGS, FaultClassifier.load())
    speeds = SpeedHistory()
    monitor.declare_healthy(10)
    signal = machine.samples(0.0, 8.0)
    _, speed = machine.speed(0.0, 8.0)
    learned = None
    for block in range(80):  # 0.1 s blocks, the speed stream's ahead of the vibration's
        speeds.add(Waveform(speed[block * 100:(block + 1) * 100, None], SPEED_RATE, block * 100, ("rotor_speed",),
                            ("rad/s",), 0))
        part = signal[block * 2000:(block + 1) * 2000, None]
        for event in monitor.add(Waveform(part, RATE, block * 2000, ("pinion_accel_y",), ("m/s^2",), 0), speeds):
            learned = event.learned or learned
    assert learned is not None and learned.speed_lag == pytest.approx(machine.lag, abs=0.2e-3)
    assert monitor.speed_lag == learned.speed_lag and monitor.machine_baseline.speed_lag == learned.speed_lag
