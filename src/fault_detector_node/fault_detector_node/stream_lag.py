"""How long the vibration lags the speed stream, learnt from the windows the operator declares healthy.

The speed stream comes from the drive; the vibration reaches the accelerometer's samples later, through the
structure's path (a housing mode's group delay at resonance is 1 / (zeta omega): 1.6 ms for a 3.4 kHz mode at
zeta 0.03) and through the acquisition's anti-aliasing filter (half a linear-phase FIR's length: 1.26 ms in the
twin's). At a steady speed the lag only turns the window's angles, which the tooth trend's alignment undoes. While
the speed changes the angle the speed stream gives runs ahead of the vibration's by the speed's change times the
lag, and a high order smears: on paper_realistic under its 60-50-60 Hz sweep (about 5 % of the speed within a
window) the sixth mesh harmonic turns by about 2.5 rad over a window at 2.5 ms. The wheel's pitch errors, whose
response fills the orders around it, then no longer separate from the pinion's average (``tooth_trend
.pinion_turns``) and leave in it a pattern that depends on where the wheel stood at the window's start.

The lag is the one at which the declared windows are most synchronous: the share of a window's energy that its
pinion's and wheel's synchronous averages hold (``synchronous_share``), averaged over up to ``LAG_WINDOWS`` of them
spread over the declared period, is largest. It is taken on a grid of ``LAG_STEP`` over +-``MAX_LAG`` and refined by
a parabola through the best point and its neighbours. Where the share does not change with the lag by more than
``FLAT_SHARE`` (a speed that never changed while declared), the lag cannot be told and is 0.
Measured on paper_realistic seed 1 (docs/model_parameters.md, "The speed stream's lag"): the share is 0.655 at no
lag, 0.897 at 2.5 ms and 0.770 at 4 ms under the sweep; 0.931 and 0.949 under a +-10 % random load; 0.9519 and
0.9534 at the rated supply, whose 2 % periodic load moves the speed a little.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .analysis import AnalysisSettings, angle_resampled
from .order_tracking import angle_grid
from .tooth_trend import pinion_turns

LAG_STEP = 1e-3  # [s]
MAX_LAG = 8e-3  # [s] either way
LAG_WINDOWS = 30
FLAT_SHARE = 1e-4  # [-] of a window's energy


@dataclass(frozen=True)
class RawWindow:
    """A declared window as it arrived: its samples, the time of its first, and the speed stream around it."""

    samples: np.ndarray
    start: float  # [s]
    speed_times: np.ndarray  # [s], covering [start - MAX_LAG, end + MAX_LAG] where the stream does
    speeds: np.ndarray  # [rad/s]


def synchronous_share(window: RawWindow, lag: float, sample_rate: float, settings: AnalysisSettings) -> float:
    """The share of the window's energy, resampled in the pinion's angle with the vibration ``lag`` [s] behind the
    speed stream, that its pinion's and its wheel's synchronous averages hold."""
    grid = angle_grid(window.samples.shape[0], sample_rate, window.start, window.speed_times, window.speeds, lag)
    resampled = grid.resample(window.samples)
    angle = angle_resampled(resampled - resampled.mean(), sample_rate, grid.mean_frequency, settings.tsa_points)
    turns = pinion_turns(angle, settings.tsa_points, settings.pinion_teeth, settings.wheel_teeth)
    total = float(np.mean(angle[:turns.size] ** 2))
    unsynchronous = float(np.mean((turns - turns.mean(axis=0)) ** 2))
    return 1.0 - unsynchronous / total if total > 0 else 0.0


def learn_lag(windows: list[RawWindow], sample_rate: float, settings: AnalysisSettings) -> float:
    """The lag [s] of the vibration behind the speed stream at which ``windows`` are most synchronous (module
    docstring); 0 where it cannot be told. Windows the speed stream does not turn forward over are left out."""
    if not windows:
        return 0.0
    chosen = [windows[i] for i in np.unique(np.linspace(0, len(windows) - 1, LAG_WINDOWS).round().astype(int))]
    lags = np.arange(-MAX_LAG, MAX_LAG + 0.5 * LAG_STEP, LAG_STEP)
    rows = []
    for window in chosen:
        try:
            rows.append([synchronous_share(window, lag, sample_rate, settings) for lag in lags])
        except ValueError:
            continue
    if not rows:
        return 0.0
    shares = np.mean(rows, axis=0)
    if np.ptp(shares) <= FLAT_SHARE:
        return 0.0
    best = int(np.argmax(shares))
    if 0 < best < lags.shape[0] - 1:
        before, at, after = shares[best - 1:best + 2]
        curvature = before - 2.0 * at + after
        if curvature < 0:
            return float(lags[best] + 0.5 * (before - after) / curvature * LAG_STEP)
    return float(lags[best])
