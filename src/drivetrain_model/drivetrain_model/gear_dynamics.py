"""The 6-DOF translational-torsional spur gear pair of the paper's eqs. (27)-(28), and the coupled drivetrain.

Conventions (docs/model_parameters.md): both rotations are positive in the sense that compresses the mesh, so the
driven gear turns with theta_2 decreasing and its physical speed is -omega_2; the lever arms on the line of
action are the base radii. The mesh force is k(theta_1) delta + c d(delta)/dt while the teeth touch
(delta > 0 and a tooth pair able to carry load, k > 0), never pulling (clipped at 0), and zero otherwise: the
fault stages whose stiffness vanishes produce real contact loss. The stiffness is looked up by the pinion's
angle, not by time, so start-up and speed changes stay right. A pair with manufacturing errors
(``transmission_error``) has delta and its rate less the errors' transmission error and its rate, and the
stiffness looked up where the pinion's eccentric teeth are.

The load on gear 2 may fluctuate about its setpoint (``load_fluctuation``): the kernel takes what it adds per
step.

The pinion shaft carries the motor rotor rigidly: its inertia is J_1 plus the rotor's, its friction is the
motor's. The load on gear 2 is a passive brake torque T_L (never below 0): it opposes the gear's rotation and
fades in linearly below ``load_fade_speed`` so that it never drives the drivetrain backwards at standstill.

One kernel integrates two configurations with the same equations and the same fixed-step RK4:
``GEAR_ONLY`` (torque given per step: the co-simulation's gear side), ``COUPLED`` (motor and gears together:
the reference run).
"""
from __future__ import annotations

import math

import numpy as np

from .geometry import GearPairParameters
from .induction_motor import motor_derivatives
from .inverter import advance_supply, step_voltage
from .jit import inline_kernel, kernel
from .parameters import GearDynamicsParameters, MotorParameters

# Layout of the drivetrain state vector: motor fluxes first, then the gear pair (positions, velocities).
X1, Y1, TH1, X2, Y2, TH2, VX1, VY1, W1, VX2, VY2, W2 = range(4, 16)
STATE_SIZE = 16
# Per-step outputs of the kernel
OUT_AX1, OUT_AY1, OUT_AX2, OUT_AY2, OUT_FORCE, OUT_TORQUE, OUT_SPEED, OUT_ANGLE = range(8)
OUT_BEARING_X1, OUT_BEARING_Y1, OUT_BEARING_X2, OUT_BEARING_Y2 = range(8, 12)  # bearing forces on the housing [N]
OUTPUT_SIZE = 12
GEAR_ONLY, COUPLED = 0, 1
TWO_PI = 2.0 * math.pi


def gear_parameter_array(p: GearDynamicsParameters, motor: MotorParameters, pair: GearPairParameters) -> np.ndarray:
    """The kernel's parameters; the pinion shaft carries the motor rotor (its inertia and friction)."""
    alpha = pair.pinion.pressure_angle
    return np.array([p.pinion_mass, p.gear_mass, p.pinion_inertia + motor.rotor_inertia, p.gear_inertia,
                     p.bearing_stiffness, p.bearing_damping, p.mesh_damping, pair.pinion.base_radius,
                     pair.gear.base_radius, math.sin(alpha), math.cos(alpha), motor.friction, p.load_fade_speed,
                     p.load_ramp, 1.0 / p.pinion_mass, 1.0 / p.gear_mass,
                     1.0 / (p.pinion_inertia + motor.rotor_inertia), 1.0 / p.gear_inertia], dtype=np.float64)


G_M1, G_M2, G_J1, G_J2, G_KB, G_CB, G_CM, G_RB1, G_RB2, G_SIN, G_COS, G_FRIC, G_FADE, G_RAMP = range(14)
# the reciprocals of the masses and inertias: a product is a third of a division's latency in the derivatives
G_INV_M1, G_INV_M2, G_INV_J1, G_INV_J2 = range(14, 18)


@kernel
def table_position(n, angle):
    """Where ``angle`` falls on a uniform n-point grid over one revolution: (i, i + 1 mod n, fraction).

    An angle in [0, 2 pi) takes one floor, with no remainder: on the integration's chain of dependent stages a
    lookup's latency counts, and the integration hands in such angles, give or take a step's rotation
    (``gear_derivatives``'s turns). Any other angle takes the integer remainder."""
    pos = angle * (n / (2.0 * math.pi))
    whole = math.floor(pos)
    frac = pos - whole
    i = int(whole)
    if i >= n or i < 0:
        i %= n
    j = i + 1
    if j == n:
        j = 0
    return i, j, frac


@inline_kernel
def mesh_stiffness_at(table, angle):
    """Periodic linear interpolation of a uniform table over one pinion revolution."""
    i, j, frac = table_position(table.shape[0], angle)
    return table[i] * (1.0 - frac) + table[j] * frac


@inline_kernel
def gear_derivatives(gp, table, errors, y, torque, load, dy, aux, pinion_turns=0.0, gear_turns=0.0):
    """Eqs. (27)-(28): writes d(gear state)/dt into dy[4:16]; aux gets (mesh force, torque).

    pinion_turns, gear_turns: whole revolutions [rad] taken off theta_1 and -theta_2 before the table lookups,
    which are periodic, so any values give the same derivatives to rounding; the integration takes off those
    of the step's start, so that every lookup starts from an angle within a revolution (``table_position``).

    errors (None for an ideal pair: numba then compiles the kernels without the lookups, as fast as before they
    existed; else ``transmission_error.error_tables``): the transmission error [m] over
    a pinion revolution (row 0) and over a gear revolution (row 1), looked up by each gear's physical angle
    (theta_1, -theta_2); the shift [rad] of the mesh cycle by the pinion's eccentricity (row 2): the stiffness is
    looked up where the displaced teeth are; the error's rate per radian of each gear's rotation (rows 3, 4): the
    damper acts on the rate of the deflection less the error's. load: the brake torque on gear 2 [N m] (its
    fluctuation included), never below 0."""
    s, c = gp[G_SIN], gp[G_COS]
    delta = (y[X2] - y[X1]) * s + (y[Y2] - y[Y1]) * c + gp[G_RB1] * y[TH1] + gp[G_RB2] * y[TH2]
    ddelta = (y[VX2] - y[VX1]) * s + (y[VY2] - y[VY1]) * c + gp[G_RB1] * y[W1] + gp[G_RB2] * y[W2]
    roll = y[TH1] - pinion_turns
    if errors is not None:
        # the pinion's rows (0, 2, 3) share one grid position, the gear's (1, 4) another
        i, j, f = table_position(errors.shape[1], roll)
        gi, gj, gf = table_position(errors.shape[1], -y[TH2] - gear_turns)
        delta -= (errors[0, i] * (1.0 - f) + errors[0, j] * f) + (errors[1, gi] * (1.0 - gf) + errors[1, gj] * gf)
        ddelta -= ((errors[3, i] * (1.0 - f) + errors[3, j] * f) * y[W1]
                   - (errors[4, gi] * (1.0 - gf) + errors[4, gj] * gf) * y[W2])
        roll -= errors[2, i] * (1.0 - f) + errors[2, j] * f
    k = mesh_stiffness_at(table, roll)
    force = 0.0
    if delta > 0.0 and k > 0.0:
        force = max(0.0, k * delta + gp[G_CM] * ddelta)
    # passive brake on gear 2: opposes its physical rotation (-omega_2), fading in near standstill
    fade = min(1.0, max(-1.0, -y[W2] / gp[G_FADE]))
    brake = max(0.0, load) * fade
    kb, cb = gp[G_KB], gp[G_CB]
    for i in range(6):
        dy[X1 + i] = y[VX1 + i]
    dy[VX1] = (force * s - kb * y[X1] - cb * y[VX1]) * gp[G_INV_M1]
    dy[VY1] = (force * c - kb * y[Y1] - cb * y[VY1]) * gp[G_INV_M1]
    dy[W1] = (torque - gp[G_FRIC] * y[W1] - force * gp[G_RB1]) * gp[G_INV_J1]
    dy[VX2] = (-force * s - kb * y[X2] - cb * y[VX2]) * gp[G_INV_M2]
    dy[VY2] = (-force * c - kb * y[Y2] - cb * y[VY2]) * gp[G_INV_M2]
    dy[W2] = (brake - force * gp[G_RB2]) * gp[G_INV_J2]
    aux[0] = force
    aux[1] = torque


@inline_kernel
def drivetrain_derivatives(mode, mp, gp, table, errors, y, u_ds, u_qs, torque_in, load, dy, aux, pinion_turns=0.0,
                           gear_turns=0.0):
    if mode == COUPLED:
        d = motor_derivatives(mp, y[0], y[1], y[2], y[3], u_ds, u_qs, y[W1])
        dy[0], dy[1], dy[2], dy[3] = d[0], d[1], d[2], d[3]
        torque = d[4]
    else:
        dy[0] = dy[1] = dy[2] = dy[3] = 0.0
        torque = torque_in
    gear_derivatives(gp, table, errors, y, torque, load, dy, aux, pinion_turns, gear_turns)


@kernel
def drivetrain_block(mode, mp, ip, gp, table, errors, y, supply, load_state, first_step, n, dt, torque_in,
                     load_in, out):
    """Advance the drivetrain state ``y`` in place by n RK4 steps of dt.

    supply: [angle, frequency, target] of the inverter (COUPLED only), updated in place.
    load_state: [present load torque, setpoint], updated in place (the load ramps to its setpoint).
    torque_in: motor torque per step (GEAR_ONLY). load_in: what the brake torque adds to its ramped setpoint
    per step [N m]. out[k] gets the accelerations of both gear centres, the mesh force and the motor torque at
    the end of step k, the pinion speed and angle, and the bearing forces on the housing.
    """
    m = STATE_SIZE  # a constant, so that the loops over the state unroll
    stages = np.zeros((4, m))  # RK4's k1 ... k4 (zeros: stage 0 weighs k4 by 0)
    state = np.empty(m)  # where the next stage is evaluated
    aux = np.empty(2)
    kb, cb = gp[G_KB], gp[G_CB]
    ramp = gp[G_RAMP] * dt
    u_ds, u_qs = _step_input(mode, ip, supply, first_step, dt)
    for step in range(n):
        # The next step's input first: it depends on the supply alone, and taken here it stays off the chain of
        # dependent stages below.
        if mode == COUPLED:
            supply[0], supply[1] = advance_supply(ip, dt, supply[0], supply[1], supply[2])
        next_ds, next_qs = _step_input(mode, ip, supply, first_step + step + 1, dt)
        # One call site of the (inlined) derivatives for every evaluation: the block's first k1 (stage 0), then
        # per step k2, k3, k4 and the derivative at the end of the step, which is the next step's k1 (with the
        # next step's inputs; the accelerations and the mesh force do not depend on them) and gives the step's
        # outputs: the accelerations of both gear centres, what an accelerometer on each bearing housing senses.
        pinion_turns, gear_turns = _whole_turns(y)
        for stage in range(0 if step == 0 else 1, 5):
            inputs = step
            if stage < 4:
                weight = 0.0 if stage == 0 else (dt if stage == 3 else 0.5 * dt)
                for i in range(m):
                    state[i] = y[i] + weight * stages[stage - 1, i]
            else:
                for i in range(m):
                    y[i] += dt / 6.0 * (stages[0, i] + 2.0 * stages[1, i] + 2.0 * stages[2, i] + stages[3, i])
                    state[i] = y[i]
                if load_state[0] < load_state[1]:
                    load_state[0] = min(load_state[1], load_state[0] + ramp)
                elif load_state[0] > load_state[1]:
                    load_state[0] = max(load_state[1], load_state[0] - ramp)
                u_ds, u_qs = next_ds, next_qs
                inputs = min(step + 1, n - 1)
            drivetrain_derivatives(mode, mp, gp, table, errors, state, u_ds, u_qs, torque_in[inputs],
                                   load_state[0] + load_in[inputs], stages[stage % 4], aux, pinion_turns, gear_turns)
        out[step, OUT_AX1] = stages[0, VX1]
        out[step, OUT_AY1] = stages[0, VY1]
        out[step, OUT_AX2] = stages[0, VX2]
        out[step, OUT_AY2] = stages[0, VY2]
        out[step, OUT_FORCE] = aux[0]
        out[step, OUT_TORQUE] = aux[1] if mode == COUPLED else torque_in[step]
        out[step, OUT_SPEED] = y[W1]
        out[step, OUT_ANGLE] = y[TH1]
        out[step, OUT_BEARING_X1] = kb * y[X1] + cb * y[VX1]
        out[step, OUT_BEARING_Y1] = kb * y[Y1] + cb * y[VY1]
        out[step, OUT_BEARING_X2] = kb * y[X2] + cb * y[VX2]
        out[step, OUT_BEARING_Y2] = kb * y[Y2] + cb * y[VY2]


@kernel
def _whole_turns(y):
    """The whole revolutions [rad] of theta_1 and -theta_2 in state ``y``."""
    return (TWO_PI * math.floor(y[TH1] * (1.0 / TWO_PI)), TWO_PI * math.floor(-y[TH2] * (1.0 / TWO_PI)))


@inline_kernel
def _step_input(mode, ip, supply, step, dt):
    """The inverter's average voltage over integration step ``step`` (COUPLED only)."""
    if mode == COUPLED:
        return step_voltage(ip, step * dt, dt, supply[0], supply[1])
    return 0.0, 0.0
