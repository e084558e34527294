"""Induction motor: the dq model of the paper's eqs. (24)-(26), fed by the inverter, stepped block by block.

Frame: stator-fixed (omega = 0 in eq. 24), so the inverter's voltages enter after a Clarke transform and no
angle has to be tracked. States are the four flux linkages. The rotor's electrical speed is
``omega_r = p * omega_mech``.

Readings of Table 5 (docs/model_parameters.md): the table's "stator/rotor inductance" 0.002191 H are the leakage
inductances, and eq. (25) needs self inductances, L_s = L_ls + L_m and L_r = L_lr + L_m. We keep the table's
L_m = 0.07641 H (the same machine is usually quoted with 0.07614 H; the difference moves the rated speed by
well under 1 rpm). ``p`` in eq. (26) is the number of pole *pairs* (the factor 1.5 p belongs to the
amplitude-invariant transform with pole pairs); the machine is 4-pole, p = 2, 1800 rpm synchronous at 60 Hz.

The model is electrical only: the shaft speed comes from outside (the gear model, which carries the rotor
inertia with the pinion), the electromagnetic torque goes out. This is the split the co-simulation uses.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from .inverter import SupplyProfile, advance_supply, inverter_array, step_voltage
from .jit import inline_kernel, kernel
from .parameters import InverterParameters, MotorParameters


def motor_array(p: MotorParameters) -> np.ndarray:
    """The kernels' view of the motor parameters (indexed by the M_* constants)."""
    return np.array([p.stator_resistance, p.rotor_resistance, p.stator_inductance, p.rotor_inductance,
                     p.mutual_inductance, p.pole_pairs], dtype=np.float64)


# Indices into motor_array() and into the motor state vector
M_RS, M_RR, M_LS, M_LR, M_LM, M_P = range(6)
S_PSI_DS, S_PSI_QS, S_PSI_DR, S_PSI_QR, S_THETA, S_FREQ, S_TARGET = range(7)
MOTOR_STATE_SIZE = 7


@inline_kernel
def currents(mp, psi_ds, psi_qs, psi_dr, psi_qr):
    """Eq. (25) solved for the currents: (i_ds, i_qs, i_dr, i_qr) [A] from the flux linkages."""
    ls, lr, lm = mp[M_LS], mp[M_LR], mp[M_LM]
    det = ls * lr - lm * lm
    return ((lr * psi_ds - lm * psi_dr) / det, (lr * psi_qs - lm * psi_qr) / det,
            (ls * psi_dr - lm * psi_ds) / det, (ls * psi_qr - lm * psi_qs) / det)


@inline_kernel
def motor_derivatives(mp, psi_ds, psi_qs, psi_dr, psi_qr, u_ds, u_qs, omega_mech):
    """d(psi)/dt of eq. (24) in the stationary frame, and the torque of eq. (26)."""
    i_ds, i_qs, i_dr, i_qr = currents(mp, psi_ds, psi_qs, psi_dr, psi_qr)
    omega_r = mp[M_P] * omega_mech
    d_ds = u_ds - mp[M_RS] * i_ds
    d_qs = u_qs - mp[M_RS] * i_qs
    d_dr = -mp[M_RR] * i_dr - omega_r * psi_qr
    d_qr = -mp[M_RR] * i_qr + omega_r * psi_dr
    return d_ds, d_qs, d_dr, d_qr, electromagnetic_torque(mp, psi_ds, psi_qs, i_ds, i_qs)


@inline_kernel
def electromagnetic_torque(mp, psi_ds, psi_qs, i_ds, i_qs):
    """Eq. (26) [N m] from the stator flux linkages and currents."""
    return 1.5 * mp[M_P] * (psi_ds * i_qs - psi_qs * i_ds)


@kernel
def torque_and_current(mp, state):
    """Eq. (26)'s torque [N m] and the stator current (i_ds, i_qs) [A] of the motor state ``state``."""
    i_ds, i_qs, _, _ = currents(mp, state[S_PSI_DS], state[S_PSI_QS], state[S_PSI_DR], state[S_PSI_QR])
    return electromagnetic_torque(mp, state[S_PSI_DS], state[S_PSI_QS], i_ds, i_qs), i_ds, i_qs


@kernel
def motor_block(mp, ip, state, first_step, n, dt, speed, load, inertia, friction, drift):
    """Advance ``state`` in place by n RK4 steps from the shaft speed ``speed`` at the block start.

    With ``inertia`` > 0 the speed within the block is predicted by a rigid shaft of that inertia driven by
    the motor's own torque against ``load`` and viscous ``friction``, plus a constant ``drift`` [rad/s^2]
    that spreads a correction over the block; with ``inertia`` = 0 it is held.
    Returns the torque per step, as the mean of its values at the start and end of the step (the best
    constant stand-in for the torque over the step, which is how the gear model takes it), the shaft
    speed at the end of each step (predicted, or held) and the stator current (i_ds, i_qs) there (n, 2).
    """
    torque = np.empty(n)
    speeds = np.empty(n)
    stator = np.empty((n, 2))
    t_start = torque_and_current(mp, state)[0]
    rate = 1.0 / inertia if inertia > 0.0 else 0.0
    w = speed
    for k in range(n):
        t = (first_step + k) * dt
        u_ds, u_qs = step_voltage(ip, t, dt, state[S_THETA], state[S_FREQ])
        a, b, c, d = state[S_PSI_DS], state[S_PSI_QS], state[S_PSI_DR], state[S_PSI_QR]
        k1 = motor_derivatives(mp, a, b, c, d, u_ds, u_qs, w)
        w1 = rate * (k1[4] - load - friction * w) + drift
        w2_ = w + 0.5 * dt * w1
        k2 = motor_derivatives(mp, a + 0.5 * dt * k1[0], b + 0.5 * dt * k1[1], c + 0.5 * dt * k1[2],
                               d + 0.5 * dt * k1[3], u_ds, u_qs, w2_)
        w2 = rate * (k2[4] - load - friction * w2_) + drift
        w3_ = w + 0.5 * dt * w2
        k3 = motor_derivatives(mp, a + 0.5 * dt * k2[0], b + 0.5 * dt * k2[1], c + 0.5 * dt * k2[2],
                               d + 0.5 * dt * k2[3], u_ds, u_qs, w3_)
        w3 = rate * (k3[4] - load - friction * w3_) + drift
        w4_ = w + dt * w3
        k4 = motor_derivatives(mp, a + dt * k3[0], b + dt * k3[1], c + dt * k3[2], d + dt * k3[3],
                               u_ds, u_qs, w4_)
        w4 = rate * (k4[4] - load - friction * w4_) + drift
        for i in range(4):  # the four fluxes lead the state
            state[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        w += dt / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4)
        state[S_THETA], state[S_FREQ] = advance_supply(ip, dt, state[S_THETA], state[S_FREQ], state[S_TARGET])
        t_end, stator[k, 0], stator[k, 1] = torque_and_current(mp, state)
        torque[k] = 0.5 * (t_start + t_end)
        speeds[k] = w
        t_start = t_end
    return torque, speeds, stator


def check_supply_frequency(inverter: InverterParameters, frequency: float) -> None:
    """Raise ValueError unless ``frequency`` [Hz] is a setpoint the inverter can follow."""
    if not 0.0 <= frequency <= inverter.max_frequency:
        raise ValueError(f"supply frequency must lie in [0, {inverter.max_frequency:g}] Hz, got {frequency}")


LOAD_FILTER_TIME = 0.05  # [s] time constant of the load torque estimate of the speed prediction


def block_mean(values: np.ndarray) -> float:
    """Hann-weighted mean of one block of samples: what the motor and the gear side exchange.

    A plain mean of a block holds a non-integer number of mesh periods (6.2 at 10 ms), and its block-to-block
    scatter aliases the 621 Hz mesh ripple to |621 - 6 x 100| = 21 Hz, which the co-simulated torque then
    carries. The Hann weight suppresses components above 2 / block length by (f T)^-3 more.
    """
    weights, total = _hann_weights(values.shape[0])
    return _weighted_sum(weights, values) / total


@kernel
def _weighted_sum(weights, values):
    """sum_i weights[i] values[i], added in index order: the same on every CPU (a BLAS dot product is summed in
    an order of its CPU-specific kernel's choosing, and the exchange's chaotic runs, those with contact loss,
    carry a last-bit difference into every later sample)."""
    total = 0.0
    for i in range(values.shape[0]):
        total += weights[i] * values[i]
    return total


@functools.lru_cache(maxsize=8)
def _hann_weights(n: int) -> tuple[np.ndarray, float]:
    """The Hann weights of ``block_mean`` for a block of ``n`` samples, and their sum (every block of a run has
    the same length: computed once, not on each block of the exchange)."""
    weights = np.hanning(n + 2)[1:-1]
    weights.setflags(write=False)
    return weights, weights.sum()


@dataclass(frozen=True)
class ShaftMeasurement:
    """What the gear side measured on the pinion shaft over one block (``block_mean`` of each)."""

    speed: float  # [rad/s]
    torque: float  # [N m] load torque of the mesh on the pinion shaft (mesh force x base radius)


@dataclass(frozen=True)
class _BlockSummary:
    mean_speed: float  # predicted
    end_speed: float  # predicted


def phase_currents(alpha_beta: np.ndarray) -> np.ndarray:
    """Stator currents (n, 2) in the stationary frame -> the three phase currents (n, 3) a, b, c [A]: the
    inverse of the amplitude-invariant Clarke transform the inverter's voltages go through."""
    i_alpha, i_beta = alpha_beta[:, 0], alpha_beta[:, 1]
    h = math.sqrt(3.0) / 2.0
    return np.column_stack([i_alpha, -0.5 * i_alpha + h * i_beta, -0.5 * i_alpha - h * i_beta])


@dataclass(frozen=True)
class MotorBlock:
    torque: np.ndarray  # [N m] electromagnetic torque per step
    speed: np.ndarray  # [rad/s] shaft speed at the end of each step, as the motor sees it
    stator_alpha_beta: np.ndarray  # (n, 2) [A] the stator current in the stationary frame at the end of each step

    @property
    def stator_currents(self) -> np.ndarray:
        """(n, 3) [A] the phase currents a, b, c at the end of each step (computed when asked: the exchange asks
        after it has sent the torque)."""
        return phase_currents(self.stator_alpha_beta)


@dataclass
class MotorModel:
    """The inverter-fed motor, advanced block by block from its carried state (one fixed step ``dt``).

    In the co-simulation the motor learns what the shaft did only at block boundaries. Holding the speed
    over a block makes the exchange unstable for blocks longer than a few ms: near synchronous speed the
    torque changes by about 60 N m per rad/s, so the shaft's electromechanical time constant is ~2 ms. With
    ``pinion_inertia`` set (the inertia on the motor shaft besides the rotor: the pinion's J_1), the motor
    predicts the speed within a block with that rigid shaft, driven by its own torque against the mesh torque
    the gear side measured over the last block. The rest of the drivetrain sits behind the mesh and enters
    only through that one-block-old torque; its inertia referred to the shaft (J_2 (z1/z2)^2 = 0.013 kg m^2)
    is small against the shaft's (0.107), which keeps the delayed coupling stable. The predicted trajectory
    is corrected by the measured mean speed at every block.
    """

    dt: float
    motor: MotorParameters = field(default_factory=MotorParameters)
    inverter: InverterParameters = field(default_factory=InverterParameters)
    supply_frequency: float = 60.0  # [Hz] initial setpoint
    start_from_standstill: bool = True  # the supply starts at 0 Hz and ramps to the setpoint (else: at it)
    pinion_inertia: float | None = None  # [kg m^2] None: hold the measured speed over each block

    def __post_init__(self):
        if not 0 < self.dt <= 1.0 / (8 * self.inverter.carrier_frequency):
            raise ValueError(f"step {self.dt} s too coarse for a {self.inverter.carrier_frequency} Hz carrier")
        self._mp = motor_array(self.motor)
        self._ip = inverter_array(self.inverter)
        self.state = np.zeros(MOTOR_STATE_SIZE)
        self._profile: tuple[SupplyProfile, int] | None = None  # and the step it started at
        self.set_supply_frequency(self.supply_frequency)
        self.state[S_FREQ] = 0.0 if self.start_from_standstill else self.supply_frequency
        self.step_index = 0
        self._previous: _BlockSummary | None = None  # the predicted speed of the last block
        self._load = 0.0  # [N m] filtered mesh torque

    def set_supply_frequency(self, frequency: float) -> None:
        """New setpoint [Hz]; the inverter ramps to it at ``inverter.frequency_ramp``. Ends a profile."""
        check_supply_frequency(self.inverter, frequency)
        self.state[S_TARGET] = frequency
        self._profile = None

    def set_supply_profile(self, profile: SupplyProfile) -> None:
        """A setpoint over time, from the next block on; its time 0 is the next block's start."""
        check_supply_frequency(self.inverter, profile.highest)
        self._profile = (profile, self.step_index)

    @property
    def frequency(self) -> float:
        return float(self.state[S_FREQ])

    @property
    def synchronous_speed(self) -> float:
        """Mechanical speed of the rotating field at the present supply frequency [rad/s]."""
        return 2.0 * math.pi * self.frequency / self.motor.pole_pairs

    def advance(self, n: int, shaft: ShaftMeasurement | None) -> MotorBlock:
        """n steps from what the shaft did over the previous block (None: nothing measured yet, at rest)."""
        if self._profile is not None:
            profile, first = self._profile
            self.state[S_TARGET] = profile.frequency_at((self.step_index - first) * self.dt)
        friction = self.motor.friction
        start, load, drift = 0.0, 0.0, 0.0
        last = self._previous
        if shaft is not None and self.pinion_inertia is None:
            start = shaft.speed
        elif shaft is not None and last is None:
            start, load = shaft.speed, shaft.torque
            self._load = shaft.torque
        elif shaft is not None:
            # Continue the predicted trajectory and steer it by the last block's mean error over this block
            # (a jump would put a kink into the torque at every block start). The mean filters out the
            # mesh-frequency speed ripple (several periods per block). The load follows the measured mesh
            # torque through a first-order filter: a block's mean holds a non-integer number of mesh
            # periods, and the block-to-block scatter of the raw mean would step the prediction.
            self._load += min(1.0, n * self.dt / LOAD_FILTER_TIME) * (shaft.torque - self._load)
            start, load = last.end_speed, self._load
            drift = (shaft.speed - last.mean_speed) / (n * self.dt)
        inertia = 0.0 if self.pinion_inertia is None else self.motor.rotor_inertia + self.pinion_inertia
        torque, speed, stator = motor_block(self._mp, self._ip, self.state, self.step_index, n, self.dt, start,
                                            load, inertia, friction, drift)
        self._previous = _BlockSummary(block_mean(speed), float(speed[-1]))
        self.step_index += n
        return MotorBlock(torque, speed, stator)


STALL_SLIP = 0.5  # [-] a slip this large is far beyond the breakdown slip (about 0.1 for Table 5's motor)
STALL_AFTER = 3.0  # [s] of simulated time at that slip: longer than a start from rest takes


@dataclass
class StallWatch:
    """Tells a stalled motor (a load beyond the breakdown torque) from one starting up: the slip stays above
    STALL_SLIP for longer than STALL_AFTER while the supply is on."""

    slow_since: float | None = None  # [s] simulated time since which the slip has stayed above STALL_SLIP

    def update(self, time: float, speed: float, synchronous_speed: float) -> bool:
        """True while the motor is stalled, given its speed and synchronous speed [rad/s] at ``time`` [s]."""
        if synchronous_speed <= 0.0 or speed > (1.0 - STALL_SLIP) * synchronous_speed:
            self.slow_since = None
            return False
        if self.slow_since is None:
            self.slow_since = time
        return time - self.slow_since > STALL_AFTER


def steady_state_slip(motor: MotorParameters, line_voltage: float, supply_frequency: float,
                      shaft_torque: float) -> float:
    """Slip [-] at which the T-equivalent circuit (per phase, the table's leakage and mutual inductances) gives
    ``shaft_torque`` [N m] plus the rotor's viscous friction, on a sinusoidal supply of ``line_voltage`` [V, line
    RMS] at ``supply_frequency`` [Hz]; the operating branch (slip below the pull-out slip, under 0.3)."""
    from scipy.optimize import brentq

    ws = 2.0 * math.pi * supply_frequency
    v = line_voltage / math.sqrt(3.0)
    zs = motor.stator_resistance + 1j * ws * motor.stator_leakage_inductance
    zm = 1j * ws * motor.mutual_inductance

    def balance(slip: float) -> float:
        zr = motor.rotor_resistance / slip + 1j * ws * motor.rotor_leakage_inductance
        i_r = v / (zs + zm * zr / (zm + zr)) * zm / (zm + zr)
        torque = 3.0 * motor.pole_pairs * abs(i_r) ** 2 * motor.rotor_resistance / (slip * ws)
        return torque - shaft_torque - motor.friction * (1.0 - slip) * ws / motor.pole_pairs

    return float(brentq(balance, 1e-9, 0.3, xtol=1e-14))
