"""Computed order tracking: a window resampled at equal increments of the shaft angle.

While the speed changes, a mesh harmonic sweeps across frequency bins and its sidebands smear into each other.
Integrating the measured shaft speed over the window gives the shaft angle at every sample; interpolating the
signal at equally spaced angles gives, sample for sample, what a shaft turning at the window's mean speed would
have produced: its lines stand at their orders times the mean speed again, and the analysis made for constant
speed (spectrum, sidebands, TSA, phase portrait) applies unchanged.

The vibration reaches the samples later than the shaft turns: through the structure's path and the accelerometer
chain's anti-aliasing filter, while the speed stream comes from the drive. At a steady speed a lag only turns the
window's angles; while the speed changes it stretches them, and a pattern that stands still in the shaft's angle
smears in the window's (``stream_lag``). The grid takes the angle at each sample from the speed stream ``lag``
seconds earlier.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def shaft_angle(times: np.ndarray, speed_times: np.ndarray, speeds: np.ndarray) -> np.ndarray:
    """The shaft angle [rad] at ``times`` (from 0 at the first), integrating the speed [rad/s] samples given at
    ``speed_times`` (linear between them, held beyond them) by the trapezoidal rule."""
    omega = np.interp(times, speed_times, speeds)
    steps = 0.5 * (omega[1:] + omega[:-1]) * np.diff(times)
    return np.concatenate([[0.0], np.cumsum(steps)])


@dataclass(frozen=True)
class AngleGrid:
    """Where a window's equal shaft angles fall among its samples, and the four-point Lagrange cubic's factors
    there (``angle_grid``): what every channel sampled at the same instants is resampled with."""

    index: np.ndarray  # the second of the four samples each equal angle is interpolated from
    offset: np.ndarray  # [samples] the equal angle's place after it
    below: np.ndarray  # offset - 1
    above: np.ndarray  # offset - 2
    outer: np.ndarray  # offset (offset - 1)
    inner: np.ndarray  # (offset + 1)(offset - 2)
    mean_frequency: float  # [Hz] the window's mean shaft frequency

    def resample(self, samples: np.ndarray) -> np.ndarray:
        """``samples`` at the equal angles: the Lagrange cubic through the four nearest samples (the first or last
        four at the ends)."""
        i, u, below, above = self.index, self.offset, self.below, self.above
        a, b, c, d = samples[i - 1], samples[i], samples[i + 1], samples[i + 2]
        # the four Lagrange weights -u(u-1)(u-2)/6, (u+1)(u-1)(u-2)/2, -(u+1)u(u-2)/2, (u+1)u(u-1)/6, factored
        return self.outer * (d * (u + 1.0) - a * above) / 6.0 + self.inner * (b * below - c * u) / 2.0


def angle_grid(n: int, sample_rate: float, start: float, speed_times: np.ndarray, speeds: np.ndarray,
               lag: float = 0.0) -> AngleGrid:
    """The ``AngleGrid`` of a window of ``n`` samples taken at ``sample_rate`` from time ``start``, resampled to as
    many equal shaft-angle increments over the window, the vibration at each sample being the shaft's ``lag`` [s]
    before it (negative: after). ValueError for a shaft that does not turn forward over it."""
    times = start + np.arange(n) / sample_rate
    angle = shaft_angle(times - lag, speed_times, speeds)
    if not np.all(np.diff(angle) > 0):
        raise ValueError("the shaft does not turn forward over the whole window")
    # n samples over n - 1 sample intervals, at the mean angular speed of the window: the instant each equal
    # angle is reached (the angle is smooth in time: linear interpolation is exact to well under a sample), and
    # the signal there by four-point cubic interpolation on its uniform time grid (linear interpolation would
    # low-pass it: 0.3 % off a mesh line 40 samples a period long, a fifth off one at a quarter of the rate).
    mean_frequency = angle[-1] / (2 * np.pi * (times[-1] - times[0]))
    position = np.interp(np.linspace(0.0, angle[-1], n), angle, np.arange(n, dtype=np.float64))
    i = np.clip(np.floor(position).astype(np.int64), 1, n - 3)
    u = position - i
    below, above = u - 1.0, u - 2.0
    return AngleGrid(i, u, below, above, u * below, (u + 1.0) * above, float(mean_frequency))
