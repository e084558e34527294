"""Three-phase voltage source inverter: constant V/f with boost, sinusoidal PWM against a triangular carrier.

Readings of Table 5 (docs/model_parameters.md): U = U_0 + (U_N - U_0) f / f_N is the line-to-line RMS voltage
the V/f law asks for; the carrier is a 2500 Hz triangle of amplitude 500 V and the phase references, in
volts, are compared with it directly, i.e. a 1000 V DC link with each leg at +-V_dc/2. At 60 Hz the phase
reference peak is 460 sqrt(2/3) = 375.6 V, a modulation index of 0.75.

Each leg (two switches) connects its phase to +V_dc/2 when the reference is above the carrier, to -V_dc/2
otherwise; the Y-connected motor sees the leg voltages less their common mode. The models integrate with a
fixed step, so the inverter returns the *average* phase voltage over each step, with each leg's switching
instants inside the step solved for exactly: the flux, an integral of the voltage, then sees every pulse
with its true width, whatever the step.

The ``sine`` supply (``pwm=False``) is the ideal sinusoidal source of the same V/f law, for validating the
motor model against its steady-state equivalent circuit.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .jit import inline_kernel, kernel
from .parameters import InverterParameters

TWO_PI = 2.0 * math.pi


def inverter_array(p: InverterParameters) -> np.ndarray:
    """The kernels' view of the inverter parameters (indexed by the I_* constants)."""
    return np.array([p.rated_voltage, p.rated_frequency, p.boost_voltage, p.carrier_amplitude,
                     p.carrier_frequency, p.frequency_ramp, 1.0 if p.pwm else 0.0], dtype=np.float64)


def phase_peak_voltage(p: InverterParameters, frequency: float) -> float:
    """Peak of the phase reference voltage [V] that the V/f law asks for at ``frequency``."""
    return float(phase_peak(inverter_array(p), frequency))


# Indices into inverter_array()
I_UN, I_FN, I_U0, I_AC, I_FC, I_RAMP, I_PWM = range(7)


@inline_kernel
def phase_peak(ip, frequency):
    """The V/f law with boost, U = U_0 + (U_N - U_0) f / f_N (line RMS), as a phase peak voltage [V]."""
    line_rms = ip[I_U0] + (ip[I_UN] - ip[I_U0]) * frequency / ip[I_FN]
    return line_rms * math.sqrt(2.0 / 3.0)


@kernel
def carrier(t, amplitude, frequency):
    """Symmetric triangle, +amplitude at t = 0 (and at every whole carrier period)."""
    phase = t * frequency - math.floor(t * frequency)
    return amplitude * (4.0 * abs(phase - 0.5) - 1.0)


@kernel
def _fraction_positive(g0, g1):
    """Fraction of [0, 1] on which the linear function from g0 to g1 is positive."""
    if g0 > 0.0 and g1 > 0.0:
        return 1.0
    if g0 <= 0.0 and g1 <= 0.0:
        return 0.0
    crossing = g0 / (g0 - g1)
    return crossing if g0 > 0.0 else 1.0 - crossing


@inline_kernel
def _carrier_points(t0, t1, ip):
    """The carrier over a step [t0, t1]: (its next vertex after t0, its value at t0, at that vertex, at t1).

    The carrier is linear between its vertices; a step (at most 1/8 of a carrier period long) contains at most
    one vertex. The three legs share these points."""
    fc = ip[I_FC]
    amplitude = ip[I_AC]
    vertex = (math.floor(t0 * fc * 2.0) + 1.0) / (2.0 * fc)  # next carrier peak or trough after t0
    return vertex, carrier(t0, amplitude, fc), carrier(vertex, amplitude, fc), carrier(t1, amplitude, fc)


@kernel
def _leg_high_time(r0, r1, t0, t1, points):
    """Time within [t0, t1] that a leg with reference r0 -> r1 (linear) sits above the carrier.

    ``points``: ``_carrier_points(t0, t1, ...)``; a step that holds the carrier's vertex is split there. Exact
    for a linear reference.
    """
    vertex, c0, cv, c1 = points
    if vertex >= t1:
        return (t1 - t0) * _fraction_positive(r0 - c0, r1 - c1)
    rv = r0 + (r1 - r0) * (vertex - t0) / (t1 - t0)
    first = (vertex - t0) * _fraction_positive(r0 - c0, rv - cv)
    return first + (t1 - vertex) * _fraction_positive(rv - cv, r1 - c1)


# Largest reference rotation per step [rad] for which ``_rotation`` (its series) is exact to rounding.
_SERIES_LIMIT = 0.1


@kernel
def _rotation(phi):
    """(sin phi, cos phi) by their Taylor series, exact to rounding for |phi| <= _SERIES_LIMIT (the first term
    left out is below 3e-19 there)."""
    p2 = phi * phi
    sine = phi * (1.0 - p2 / 6.0 * (1.0 - p2 / 20.0 * (1.0 - p2 / 42.0 * (1.0 - p2 / 72.0))))
    cosine = 1.0 - p2 / 2.0 * (1.0 - p2 / 12.0 * (1.0 - p2 / 30.0 * (1.0 - p2 / 56.0 * (1.0 - p2 / 90.0))))
    return sine, cosine


@inline_kernel
def step_voltage(ip, t, dt, theta, frequency):
    """Average stator voltage (alpha, beta) over [t, t + dt] for a reference at angle ``theta`` at t.

    The phase references are linear within a step (the error of that is below 1e-6 of their amplitude
    for a 10 us step at 60 Hz), so each leg's on-time against the carrier is computed exactly.
    Amplitude-invariant Clarke transform, so that eq. (26) keeps its factor 1.5.
    """
    peak = phase_peak(ip, frequency)
    phi = TWO_PI * frequency * dt
    s0, c0 = math.sin(theta), math.cos(theta)
    if phi <= _SERIES_LIMIT:  # the end of the step's reference is the start's rotated by phi: two fewer libm calls
        sp, cp = _rotation(phi)
        s1, c1 = s0 * cp + c0 * sp, c0 * cp - s0 * sp
    else:
        s1, c1 = math.sin(theta + phi), math.cos(theta + phi)
    h = math.sqrt(3.0) / 2.0
    # sin(x - 2 pi/3) = -sin x / 2 - h cos x ; sin(x + 2 pi/3) = -sin x / 2 + h cos x
    ra0, rb0, rc0 = peak * s0, peak * (-0.5 * s0 - h * c0), peak * (-0.5 * s0 + h * c0)
    ra1, rb1, rc1 = peak * s1, peak * (-0.5 * s1 - h * c1), peak * (-0.5 * s1 + h * c1)
    if ip[I_PWM] > 0.5:
        half_dc = ip[I_AC]
        t1 = t + dt
        points = _carrier_points(t, t1, ip)
        la = half_dc * (2.0 * _leg_high_time(ra0, ra1, t, t1, points) / dt - 1.0)
        lb = half_dc * (2.0 * _leg_high_time(rb0, rb1, t, t1, points) / dt - 1.0)
        lc = half_dc * (2.0 * _leg_high_time(rc0, rc1, t, t1, points) / dt - 1.0)
        common = (la + lb + lc) / 3.0
        va, vb, vc = la - common, lb - common, lc - common
    else:
        va, vb, vc = 0.5 * (ra0 + ra1), 0.5 * (rb0 + rb1), 0.5 * (rc0 + rc1)
    return (2.0 / 3.0) * (va - 0.5 * vb - 0.5 * vc), (vb - vc) / math.sqrt(3.0)


@inline_kernel
def advance_supply(ip, dt, theta, frequency, target):
    """Reference angle and frequency after one step; the frequency ramps toward its setpoint."""
    theta = theta + TWO_PI * frequency * dt
    if theta > TWO_PI:
        theta -= TWO_PI
    ramp = ip[I_RAMP] * dt
    if frequency < target:
        frequency = min(target, frequency + ramp)
    elif frequency > target:
        frequency = max(target, frequency - ramp)
    return theta, frequency


@dataclass(frozen=True)
class SupplyProfile:
    """A supply-frequency setpoint over time: (time from the profile's start [s], frequency [Hz]) points, linear
    between them (a ramp or a sweep), the first point's frequency before it and the last one's after it. The
    inverter follows the setpoint at its own ramp rate, so a profile steeper than that is followed at the ramp."""

    points: tuple[tuple[float, float], ...]

    def __post_init__(self):
        if not self.points:
            raise ValueError("a supply profile needs at least one (time, frequency) point")
        times = [t for t, _ in self.points]
        if any(not (math.isfinite(t) and math.isfinite(f) and t >= 0.0 and f >= 0.0) for t, f in self.points):
            raise ValueError(f"supply profile points are finite (time >= 0 s, frequency >= 0 Hz): {self.points}")
        if any(b <= a for a, b in zip(times, times[1:])):
            raise ValueError(f"supply profile times must increase, got {times}")

    @classmethod
    def parse(cls, text: str) -> "SupplyProfile":
        """From "t0:f0, t1:f1, ..." (s and Hz), e.g. "0:60, 5:60, 15:30" (hold 60 Hz 5 s, then down to 30 Hz)."""
        points = []
        for item in text.split(","):
            time, colon, frequency = item.partition(":")
            try:
                points.append((float(time), float(frequency)))
            except ValueError:
                raise ValueError(f"a supply profile is 'time:frequency' pairs (s:Hz) separated by commas, e.g. "
                                 f"'0:60, 5:60, 15:30'; got {item.strip()!r}") from None
        return cls(tuple(points))

    @property
    def highest(self) -> float:
        return max(f for _, f in self.points)

    def frequency_at(self, t: float) -> float:
        times, frequencies = zip(*self.points)
        return float(np.interp(t, times, frequencies))
