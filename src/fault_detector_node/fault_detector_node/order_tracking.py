"""Computed order tracking: a window resampled at equal increments of the shaft angle.

While the speed changes, a mesh harmonic sweeps across frequency bins and its sidebands smear into each other.
Integrating the measured shaft speed over the window gives the shaft angle at every sample; interpolating the
signal at equally spaced angles gives, sample for sample, what a shaft turning at the window's mean speed would
have produced: its lines stand at their orders times the mean speed again, and the analysis made for constant
speed (spectrum, sidebands, TSA, phase portrait) applies unchanged.
"""
from __future__ import annotations

import numpy as np


def shaft_angle(times: np.ndarray, speed_times: np.ndarray, speeds: np.ndarray) -> np.ndarray:
    """The shaft angle [rad] at ``times`` (from 0 at the first), integrating the speed [rad/s] samples given at
    ``speed_times`` (linear between them, held beyond them) by the trapezoidal rule."""
    omega = np.interp(times, speed_times, speeds)
    steps = 0.5 * (omega[1:] + omega[:-1]) * np.diff(times)
    return np.concatenate([[0.0], np.cumsum(steps)])


def order_tracked(samples: np.ndarray, sample_rate: float, start: float, speed_times: np.ndarray,
                  speeds: np.ndarray) -> tuple[np.ndarray, float]:
    """``samples`` (taken at ``sample_rate`` from time ``start``) at equal shaft-angle increments, as many as
    there are samples, and the window's mean shaft frequency [Hz]: the resampled window is the signal of a shaft
    turning steadily at that frequency, sampled at ``sample_rate``. ValueError for a shaft that does not turn
    forward over the window."""
    n = samples.shape[0]
    times = start + np.arange(n) / sample_rate
    angle = shaft_angle(times, speed_times, speeds)
    if not np.all(np.diff(angle) > 0):
        raise ValueError("the shaft does not turn forward over the whole window")
    # n samples over n - 1 sample intervals, at the mean angular speed of the window: the instant each equal
    # angle is reached (the angle is smooth in time: linear interpolation is exact to well under a sample), and
    # the signal there by four-point cubic interpolation on its uniform time grid (linear interpolation would
    # low-pass it: 0.3 % off a mesh line 40 samples a period long, a fifth off one at a quarter of the rate).
    mean_frequency = angle[-1] / (2 * np.pi * (times[-1] - times[0]))
    position = np.interp(np.linspace(0.0, angle[-1], n), angle, np.arange(n, dtype=np.float64))
    return cubic_at(samples, position), float(mean_frequency)


def cubic_at(samples: np.ndarray, position: np.ndarray) -> np.ndarray:
    """``samples`` at fractional indices ``position`` (within [0, len - 1]): the Lagrange cubic through the
    four nearest samples (the first or last four at the ends)."""
    i = np.clip(np.floor(position).astype(np.int64), 1, samples.shape[0] - 3)
    u = position - i
    a, b, c, d = samples[i - 1], samples[i], samples[i + 1], samples[i + 2]
    # the four Lagrange weights -u(u-1)(u-2)/6, (u+1)(u-1)(u-2)/2, -(u+1)u(u-2)/2, (u+1)u(u-1)/6, factored
    below, above = u - 1.0, u - 2.0
    outer, inner = u * below, (u + 1.0) * above
    return outer * (d * (u + 1.0) - a * above) / 6.0 + inner * (b * below - c * u) / 2.0
