"""A gear model from outside this project: Kahraman and Singh's spur pair with a time-varying mesh stiffness and
backlash, with a cracked tooth, as the condition-monitoring literature uses it to make test signals.

The detector is calibrated on this project's twin, and every other machine it is evaluated on comes from the same
simulator. This model shares none of its equations: one torsional degree of freedom, the dynamic transmission
error along the line of action, in Kahraman and Singh's non-dimensional form (J. Sound Vib. 146(1), 1991):

    x'' + 2 zeta x' + k(tau) g(x) = F_m + F_e(tau),     g(x) = x - 1 (x > 1), 0 (|x| <= 1), x + 1 (x < -1)

with x the transmission error over the backlash b_g, tau = omega_n t, omega_n = sqrt(k_m / m_c); the mesh stiffness
k(tau) = 1 - sum_i k_i cos(i Omega tau) and the transmission-error excitation F_e(tau) = sum_i e_i (i Omega)^2
cos(i Omega tau), three harmonics each, at the non-dimensional mesh frequency Omega. The parameter values, the
cracked tooth (the stiffness 13 % lower where the tooth comes into mesh, recovering linearly over 25
non-dimensional time units, once a turn) and the use of x'' as the acceleration signal are those of the public
workflow of Climaco, Garcke and Iza-Teran (Fraunhofer SCAI, "Multi-resolution Dynamic Mode Decomposition for
Damage Detection in Wind Turbine Gearboxes", Data-Centric Engineering 2022; after Antoniadou et al., MSSP 64-65,
2015). docs/outside_evaluation.md lists them with these sources.

The equation is integrated here by fourth-order Runge-Kutta at a fixed step, STEPS_PER_SAMPLE steps a sample of
OVERSAMPLING times the output rate, and x'' is low-pass filtered and decimated to the output rate (a polyphase FIR,
the anti-aliasing a recorder's converter applies: the crack's sudden stiffness change reaches far above 10 kHz).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from scipy.signal import resample_poly

OVERSAMPLING = 8  # the integration's samples per output sample
STEPS_PER_SAMPLE = 4  # Runge-Kutta steps per integration sample
SETTLE = 0.05  # [s] integrated and dropped before the first output sample: the start from rest dies away in 1 ms


@dataclass(frozen=True)
class OutsidePair:
    """Kahraman and Singh's pair with the Fraunhofer SCAI workflow's values (the module docstring); the
    dimensional ones in SI units."""

    teeth: int = 16  # both gears
    base_radius: float = 0.05  # [m] both gears: the published geometry (the equation needs only m_c)
    inertia: float = 0.00115  # [kg m^2] each gear's
    equivalent_mass: float = 0.23  # [kg] m_c
    mesh_stiffness: float = 3.8e8  # [N/m] k_m, the mean
    backlash: float = 1e-4  # [m] b_g, the scale of x
    damping_ratio: float = 0.05  # [-] zeta
    mesh_frequency: float = 0.5  # [-] Omega, over omega_n
    mean_force: float = 0.1  # [-] F_m, the static load over m_c b_g omega_n^2
    stiffness_harmonics: tuple[float, float, float] = (0.2, 0.1, 0.05)  # [-] k_1..k_3
    error_harmonics: tuple[float, float, float] = (0.01, 0.004, 0.002)  # [-] e_1..e_3
    crack_angle: float = 67.0  # [deg] of a turn, where the cracked tooth's stiffness loss starts
    crack_duration: float = 25.0  # [-] non-dimensional time over which the loss recovers to nothing

    @property
    def natural_frequency(self) -> float:
        """omega_n [rad/s]."""
        return math.sqrt(self.mesh_stiffness / self.equivalent_mass)

    @property
    def shaft_frequency(self) -> float:
        """Either gear's rotation frequency [Hz]."""
        return self.mesh_frequency * self.natural_frequency / (2 * math.pi * self.teeth)

    @property
    def acceleration_scale(self) -> float:
        """[m/s^2] per unit of x'': b_g omega_n^2."""
        return self.backlash * self.natural_frequency ** 2


def transmission_error_acceleration(pair: OutsidePair, seconds: float, stiffness_loss: float = 0.0,
                                    rate: float = 20000.0) -> np.ndarray:
    """The dynamic transmission error's acceleration [m/s^2] over ``seconds`` at ``rate``, with the cracked
    tooth's peak stiffness loss ``stiffness_loss`` (0: healthy; the workflow's crack: 0.13)."""
    if not 0.0 <= stiffness_loss < 1.0:
        raise ValueError(f"a stiffness loss is in [0, 1), got {stiffness_loss}")
    fine = rate * OVERSAMPLING
    step = pair.natural_frequency / fine / STEPS_PER_SAMPLE  # [-] non-dimensional time
    dropped = int(round(SETTLE * fine))
    accel = _integrate(dropped + int(round(seconds * fine)), STEPS_PER_SAMPLE, step,
                       *equation_arguments(pair, stiffness_loss))
    return resample_poly(accel[dropped:], 1, OVERSAMPLING) * pair.acceleration_scale


def equation_arguments(pair: OutsidePair, stiffness_loss: float) -> tuple:
    """The non-dimensional equation's parameters after (tau, x, x') in ``_acceleration``'s order: Omega, zeta,
    F_m, k_1..3, e_1..3, the loss, a turn's and the crack's start and length in non-dimensional time."""
    turn = 2 * math.pi * pair.teeth / pair.mesh_frequency
    return (pair.mesh_frequency, pair.damping_ratio, pair.mean_force,
            np.asarray(pair.stiffness_harmonics, dtype=np.float64), np.asarray(pair.error_harmonics, dtype=np.float64),
            stiffness_loss, turn, pair.crack_angle / 360.0 * turn, pair.crack_duration)


@numba.njit(cache=True, error_model="numpy")
def _acceleration(tau, x, v, omega, zeta, mean_force, stiffness, errors, loss, turn, crack_start, crack_duration):
    """x'' of the non-dimensional equation (the module docstring) at time ``tau``."""
    k = 1.0
    force = mean_force
    for i in range(3):
        phase = (i + 1) * omega * tau
        k -= stiffness[i] * math.cos(phase)
        force += errors[i] * ((i + 1) * omega) ** 2 * math.cos(phase)
    into = tau % turn - crack_start
    if loss > 0.0 and 0.0 <= into < crack_duration:
        k *= 1.0 - loss * (1.0 - into / crack_duration)
    gap = x - 1.0 if x > 1.0 else x + 1.0 if x < -1.0 else 0.0
    return -2.0 * zeta * v - k * gap + force


@numba.njit(cache=True, error_model="numpy")
def _integrate(samples, steps, dt, omega, zeta, mean_force, stiffness, errors, loss, turn, crack_start,
               crack_duration):
    """x'' at ``samples`` instants ``steps`` Runge-Kutta steps of ``dt`` apart, from rest (x = x' = 0) at 0."""
    out = np.empty(samples)
    x, v = 0.0, 0.0
    args = (omega, zeta, mean_force, stiffness, errors, loss, turn, crack_start, crack_duration)
    for i in range(samples):
        for j in range(steps):
            tau = (i * steps + j) * dt  # not summed: millions of steps would drift the mesh phase
            a1 = _acceleration(tau, x, v, *args)
            x2, v2 = x + 0.5 * dt * v, v + 0.5 * dt * a1
            a2 = _acceleration(tau + 0.5 * dt, x2, v2, *args)
            x3, v3 = x + 0.5 * dt * v2, v + 0.5 * dt * a2
            a3 = _acceleration(tau + 0.5 * dt, x3, v3, *args)
            x4, v4 = x + dt * v3, v + dt * a3
            a4 = _acceleration(tau + dt, x4, v4, *args)
            x += dt * (v + 2.0 * v2 + 2.0 * v3 + v4) / 6.0
            v += dt * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0
        out[i] = _acceleration((i + 1) * steps * dt, x, v, *args)
    return out
