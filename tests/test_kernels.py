"""The numeric kernels one call at a time, against the paper's equations written out here and brute-force
oracles (fine sampling instead of the kernels' exact switching instants). Each call is small, so these tests
also run with the jit disabled (NUMBA_DISABLE_JIT=1), which is how make mutation runs them."""
import math

import numpy as np
import pytest

from drivetrain_model.gear_dynamics import (COUPLED, G_CB, G_CM, G_COS, G_J2, G_KB, G_M1, G_RB1, G_RB2, G_SIN,
                                            GEAR_ONLY, OUT_ANGLE, OUT_AX1, OUT_AY2, OUT_BEARING_X1, OUT_BEARING_X2,
                                            OUT_BEARING_Y1, OUT_BEARING_Y2, OUT_FORCE, OUT_SPEED, OUT_TORQUE,
                                            OUTPUT_SIZE, STATE_SIZE, TH1, TH2, VX1, VX2, VY1, VY2, W1, W2, X1, X2, Y1,
                                            Y2,
                                            drivetrain_block, gear_derivatives, gear_parameter_array,
                                            mesh_stiffness_at, table_position)
from drivetrain_model.induction_motor import (S_FREQ, S_TARGET, S_THETA, MotorModel, ShaftMeasurement, block_mean,
                                              check_supply_frequency, motor_array, motor_block, motor_derivatives,
                                              torque_and_current)
from drivetrain_model.inverter import (_SERIES_LIMIT, SupplyProfile, _carrier_points, _fraction_positive,
                                       _leg_high_time, _rotation, advance_supply, carrier, inverter_array, phase_peak,
                                       phase_peak_voltage, step_voltage)
from drivetrain_model.parameters import DrivetrainConfig, InverterParameters, MotorParameters

MOTOR = MotorParameters()
CONFIG = DrivetrainConfig()
NO_ERRORS = None  # an ideal pair: no transmission error tables
NO_LOAD = np.zeros(64)  # a steady brake torque adds nothing to its setpoint


# The kernels' parameter arrays are made in each test, not at import: mutation testing switches mutants per call.
def pwm():
    return inverter_array(InverterParameters())


def sine():
    return inverter_array(InverterParameters(pwm=False))


def motor():
    return motor_array(MOTOR)


def gears():
    return gear_parameter_array(CONFIG.dynamics, CONFIG.motor, CONFIG.pair)


def rk4(f, x: np.ndarray, dt: float) -> np.ndarray:
    """One classical Runge-Kutta step of dx/dt = f(x), written out: the oracle the kernels must agree with."""
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


# --- inverter -------------------------------------------------------------------------------------------
def test_the_v_f_law_with_boost_by_hand():
    # U = 20 + 440 f / 60 V line RMS, as a phase peak U sqrt(2/3)
    for f, line in ((0.0, 20.0), (30.0, 240.0), (60.0, 460.0), (90.0, 680.0)):
        assert phase_peak(pwm(), f) == pytest.approx(line * math.sqrt(2 / 3), rel=1e-12)
    assert phase_peak_voltage(InverterParameters(boost_voltage=0.0), 30.0) == pytest.approx(230 * math.sqrt(2 / 3))


def test_the_carrier_is_a_symmetric_triangle_starting_at_its_peak():
    fc, a = 2500.0, 500.0
    period = 1 / fc
    for t, expected in ((0.0, a), (period / 4, 0.0), (period / 2, -a), (3 * period / 4, 0.0), (period, a),
                        (period / 8, a / 2), (7 * period + period / 2, -a)):
        assert carrier(t, a, fc) == pytest.approx(expected, abs=1e-9), t


def test_the_fraction_of_a_linear_function_above_zero():
    assert _fraction_positive(1.0, 2.0) == 1.0 and _fraction_positive(-1.0, -2.0) == 0.0
    # positive throughout however close to zero either end is (a reference a fraction of a volt above the carrier)
    assert _fraction_positive(2.0, 0.5) == 1.0 and _fraction_positive(0.5, 2.0) == 1.0
    assert _fraction_positive(1e-3, 1e-6) == 1.0
    assert _fraction_positive(0.0, 0.0) == 0.0
    assert _fraction_positive(1.0, -3.0) == pytest.approx(0.25)  # positive until its zero at 1/4
    assert _fraction_positive(-1.0, 3.0) == pytest.approx(0.75)  # positive after 1/4


def brute_high_time(r0, r1, t0, t1, points=200001):
    t = np.linspace(t0, t1, points)
    r = r0 + (r1 - r0) * (t - t0) / (t1 - t0)
    above = r > np.array([carrier(x, 500.0, 2500.0) for x in t])
    return above.mean() * (t1 - t0)


@pytest.mark.parametrize("r0, r1, t0", [(100.0, 150.0, 0.0), (-300.0, 400.0, 1.7e-4), (480.0, 420.0, 3.9e-4),
                                        (-499.0, -499.5, 1.95e-4), (0.0, 10.0, 2.0e-4), (-450.0, -430.0, 5.96e-4),
                                        (470.0, 490.0, 7.95e-4)])
def test_a_leg_s_time_above_the_carrier_matches_fine_sampling(r0, r1, t0):
    dt = 1e-5  # one step, across a carrier vertex or not
    points = _carrier_points(t0, t0 + dt, pwm())
    assert _leg_high_time(r0, r1, t0, t0 + dt, points) == pytest.approx(brute_high_time(r0, r1, t0, t0 + dt),
                                                                     abs=2e-10)


@pytest.mark.parametrize("phi", [0.0, 1e-9, 3.77e-3, 0.05, _SERIES_LIMIT])
def test_the_reference_s_rotation_per_step_is_libm_s_sine_and_cosine(phi):
    sine, cosine = _rotation(phi)
    assert sine == pytest.approx(math.sin(phi), rel=4e-16, abs=0.0)
    assert cosine == pytest.approx(math.cos(phi), rel=4e-16, abs=0.0)


def brute_step_voltage(t, dt, theta, frequency, points=20001):
    """Average alpha-beta voltage over [t, t + dt], the legs sampled finely against the carrier."""
    peak = phase_peak(pwm(), frequency)
    times = np.linspace(t, t + dt, points)
    angle = theta + 2 * math.pi * frequency * (times - t)
    legs = []
    for shift in (0.0, -2 * math.pi / 3, 2 * math.pi / 3):
        reference = peak * np.sin(angle + shift)
        tri = np.array([carrier(x, 500.0, 2500.0) for x in times])
        legs.append(np.where(reference > tri, 500.0, -500.0).mean())
    common = sum(legs) / 3
    va, vb, vc = (leg - common for leg in legs)
    return (2 / 3) * (va - 0.5 * vb - 0.5 * vc), (vb - vc) / math.sqrt(3)


@pytest.mark.parametrize("t, theta, frequency", [(0.0, 0.3, 60.0), (1.37e-4, 2.0, 45.0), (2.03e-4, 5.9, 60.0)])
def test_the_pwm_step_voltage_is_the_average_of_the_switched_legs(t, theta, frequency):
    alpha, beta = step_voltage(pwm(), t, 1e-5, theta, frequency)
    ref_alpha, ref_beta = brute_step_voltage(t, 1e-5, theta, frequency)
    assert alpha == pytest.approx(ref_alpha, abs=0.06) and beta == pytest.approx(ref_beta, abs=0.06)  # of 500 V


def test_the_sine_supply_gives_the_average_reference_in_alpha_beta():
    theta, frequency, dt = 1.1, 60.0, 1e-5
    alpha, beta = step_voltage(sine(), 0.0, dt, theta, frequency)
    peak = phase_peak(sine(), frequency)
    end = theta + 2 * math.pi * frequency * dt
    # a balanced set's Clarke transform is (v_a, -(cos) ...): the phase references averaged over the step (their
    # ends' mean, the references being linear within a step)
    assert alpha == pytest.approx(0.5 * peak * (math.sin(theta) + math.sin(end)), rel=1e-12)
    assert beta == pytest.approx(-0.5 * peak * (math.cos(theta) + math.cos(end)), rel=1e-12)


def test_the_supply_angle_advances_wraps_and_the_frequency_ramps_to_its_setpoint():
    dt = 1e-5
    theta, f = advance_supply(pwm(), dt, 1.0, 60.0, 60.0)
    assert (theta, f) == (pytest.approx(1.0 + 2 * math.pi * 60 * dt), 60.0)
    theta, _ = advance_supply(pwm(), dt, 2 * math.pi - 1e-4, 60.0, 60.0)
    assert theta == pytest.approx(2 * math.pi - 1e-4 + 2 * math.pi * 60 * dt - 2 * math.pi)
    assert advance_supply(pwm(), dt, 0.0, 10.0, 60.0)[1] == pytest.approx(10.0 + 30.0 * dt)  # 30 Hz/s up
    assert advance_supply(pwm(), dt, 0.0, 10.0, 0.0)[1] == pytest.approx(10.0 - 30.0 * dt)  # and down
    assert advance_supply(pwm(), dt, 0.0, 60.0 - 1e-6, 60.0)[1] == 60.0  # never past the setpoint
    assert advance_supply(pwm(), dt, 0.0, 1e-6, 0.0)[1] == 0.0


# --- induction motor ------------------------------------------------------------------------------------
def test_the_motor_equations_24_to_26_written_out():
    fluxes = np.array([0.8, -0.3, 0.75, -0.35])
    u_ds, u_qs, omega = 300.0, -120.0, 180.0
    ls, lr, lm = MOTOR.stator_inductance, MOTOR.rotor_inductance, MOTOR.mutual_inductance
    inductance = np.array([[ls, 0, lm, 0], [0, ls, 0, lm], [lm, 0, lr, 0], [0, lm, 0, lr]])
    i_ds, i_qs, i_dr, i_qr = np.linalg.solve(inductance, fluxes)  # eq. (25)
    p, rs, rr = MOTOR.pole_pairs, MOTOR.stator_resistance, MOTOR.rotor_resistance
    expected = (u_ds - rs * i_ds, u_qs - rs * i_qs,  # eq. (24), stator frame (omega = 0)
                -rr * i_dr - p * omega * fluxes[3], -rr * i_qr + p * omega * fluxes[2],
                1.5 * p * (fluxes[0] * i_qs - fluxes[1] * i_ds))  # eq. (26)
    got = motor_derivatives(motor(), *fluxes, u_ds, u_qs, omega)
    np.testing.assert_allclose(got, expected, rtol=1e-10)
    state = np.concatenate([fluxes, [0.0, 0.0, 0.0]])
    torque, stator_d, stator_q = torque_and_current(motor(), state)
    assert torque == pytest.approx(expected[4], rel=1e-12)
    assert (stator_d, stator_q) == (pytest.approx(i_ds, rel=1e-12), pytest.approx(i_qs, rel=1e-12))


def test_the_block_mean_is_hann_weighted():
    values = np.arange(5.0) ** 2
    weights = np.hanning(7)[1:-1]
    assert block_mean(values) == pytest.approx(np.dot(weights, values) / weights.sum(), rel=1e-12)
    assert block_mean(np.full(10, 3.5)) == pytest.approx(3.5)


def test_a_motor_block_integrates_its_fluxes_with_rk4_at_a_held_speed():
    state = np.zeros(7)
    state[S_FREQ] = state[S_TARGET] = 60.0
    torque, speed, stator = motor_block(motor(), sine(), state, 0, 3, 1e-5, 150.0, 0.0, 0.0, 0.0, 0.0)
    assert speed.tolist() == [150.0] * 3  # no inertia: the speed is held
    reference = np.zeros(4)
    theta = 0.0
    ls, lr, lm = MOTOR.stator_inductance, MOTOR.rotor_inductance, MOTOR.mutual_inductance
    for step in range(3):  # RK4 written out on eq. (24), the step's voltage held
        u = step_voltage(sine(), step * 1e-5, 1e-5, theta, 60.0)
        f = lambda x: np.array(motor_derivatives(motor(), *x, *u, 150.0)[:4])  # noqa: E731
        start = motor_derivatives(motor(), *reference, 0.0, 0.0, 0.0)[4]
        reference = rk4(f, reference, 1e-5)
        end = motor_derivatives(motor(), *reference, 0.0, 0.0, 0.0)[4]
        assert torque[step] == pytest.approx(0.5 * (start + end), rel=1e-9)
        # the stator current at the step's end: eq. (25) solved for it, psi_s = L_s i_s + L_m i_r
        psi_ds, psi_qs, psi_dr, psi_qr = reference
        det = ls * lr - lm ** 2
        expected = [(lr * psi_ds - lm * psi_dr) / det, (lr * psi_qs - lm * psi_qr) / det]
        np.testing.assert_allclose(stator[step], expected, rtol=1e-9)
        theta += 2 * math.pi * 60.0 * 1e-5
    np.testing.assert_allclose(state[:4], reference, rtol=1e-10)
    assert state[S_THETA] == pytest.approx(3 * 2 * math.pi * 60.0 * 1e-5)


def test_a_motor_block_with_inertia_accelerates_the_shaft_by_its_torque():
    fluxes = np.array([0.9, 0.1, 0.85, 0.05])
    state = np.concatenate([fluxes, [0.0, 60.0, 60.0]])
    inertia, load, friction, dt, w = 0.107, 20.0, 0.01771, 1e-6, 100.0
    _, speed, _ = motor_block(motor(), sine(), state, 0, 1, dt, w, load, inertia, friction, 0.0)
    u = step_voltage(sine(), 0.0, dt, 0.0, 60.0)

    def f(x, speed_now):  # the shaft: J dw/dt = T_e - T_load - F w, beside the fluxes' eq. (24)
        d = motor_derivatives(motor(), *x, *u, speed_now)
        return np.array(d[:4]), (d[4] - load - friction * speed_now) / inertia

    k1, a1 = f(fluxes, w)
    k2, a2 = f(fluxes + 0.5 * dt * k1, w + 0.5 * dt * a1)
    k3, a3 = f(fluxes + 0.5 * dt * k2, w + 0.5 * dt * a2)
    _, a4 = f(fluxes + dt * k3, w + dt * a3)
    assert speed[0] == pytest.approx(w + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4), rel=1e-12)
    state = np.array([0.9, 0.1, 0.85, 0.05, 0.0, 60.0, 60.0])
    _, drifting, _ = motor_block(motor(), sine(), state, 0, 1, 1e-6, 100.0, 0.0, 0.0, 0.0, 5.0)
    assert drifting[0] == pytest.approx(100.0 + 5.0 * 1e-6, abs=1e-12)  # the correction's drift alone


def test_the_motor_model_starts_at_rest_or_at_its_setpoint_and_follows_the_measured_shaft():
    standstill = MotorModel(1e-5, supply_frequency=50.0)
    assert standstill.frequency == 0.0 and standstill.state[S_TARGET] == 50.0
    running = MotorModel(1e-5, supply_frequency=50.0, start_from_standstill=False)
    assert running.frequency == 50.0
    running.set_supply_frequency(40.0)
    assert running.state[S_TARGET] == 40.0 and running.frequency == 50.0
    with pytest.raises(ValueError, match=r"^supply frequency must lie in \[0, 120\] Hz, got 130.0$"):
        running.set_supply_frequency(130.0)
    MotorModel(5e-5)  # 8 steps per carrier period: the coarsest allowed
    with pytest.raises(ValueError, match="^step 6e-05 s too coarse for a 2500.0 Hz carrier$"):
        MotorModel(6e-5)
    held = MotorModel(1e-5)
    block = held.advance(4, ShaftMeasurement(120.0, 0.0))
    assert block.speed.tolist() == [120.0] * 4 and held.step_index == 4
    check_supply_frequency(InverterParameters(), 120.0)


def test_the_speed_prediction_continues_and_is_steered_by_the_measured_mean():
    model = MotorModel(1e-5, start_from_standstill=False, pinion_inertia=0.005)
    first = model.advance(100, ShaftMeasurement(180.0, 50.0))
    assert first.speed[0] != 180.0  # predicted from the first measurement on
    again = MotorModel(1e-5, start_from_standstill=False, pinion_inertia=0.005)
    again.advance(100, ShaftMeasurement(180.0, 50.0))
    slower = again.advance(100, ShaftMeasurement(170.0, 50.0))
    faster = model.advance(100, ShaftMeasurement(190.0, 50.0))
    assert abs(slower.speed[0] - faster.speed[0]) < 0.5  # both continue where the block ended
    # then steered by the 20 rad/s between the measured means, spread over the block
    assert faster.speed[-1] - slower.speed[-1] == pytest.approx(20.0, rel=0.05)


# --- gear pair ------------------------------------------------------------------------------------------
def test_the_mesh_stiffness_is_interpolated_periodically_by_pinion_angle():
    table = np.array([1.0, 3.0, 2.0, 5.0])  # at 0, 90, 180, 270 deg
    assert mesh_stiffness_at(table, 0.0) == 1.0
    assert mesh_stiffness_at(table, math.pi / 4) == pytest.approx(2.0)
    assert mesh_stiffness_at(table, 7 * math.pi / 4) == pytest.approx(3.0)  # between 5 and 1
    assert mesh_stiffness_at(table, -math.pi / 4) == pytest.approx(3.0)
    assert mesh_stiffness_at(table, 2 * math.pi + math.pi / 2) == pytest.approx(3.0)


@pytest.mark.parametrize("revolutions", [1, 7, 1000, 123456, -3])
def test_the_lookup_lands_on_the_grid_at_whole_revolutions_far_from_zero(revolutions):
    # the grid position is found by floors and a product by 1 / n: at and beside whole revolutions it must
    # still fall inside the table, on the right point
    n = 7200
    step = 2.0 * math.pi / n
    tolerance = 1e-9 * max(1, abs(revolutions))  # the angle's own rounding, in grid steps
    for offset, (i, j, fraction) in ((-0.5 * step, (n - 1, 0, 0.5)), (0.25 * step, (0, 1, 0.25))):
        got = table_position(n, 2.0 * math.pi * revolutions + offset)
        assert got[:2] == (i, j) and got[2] == pytest.approx(fraction, abs=tolerance)
    i, j, fraction = table_position(n, 2.0 * math.pi * revolutions)
    assert 0 <= i < n and j == (i + 1) % n and 0.0 <= fraction < 1.0
    assert (i + fraction) % n == pytest.approx(0.0, abs=tolerance) or n - (i + fraction) < tolerance


def gear_state(**values) -> np.ndarray:
    y = np.zeros(STATE_SIZE)
    for name, value in values.items():
        y[{"x1": X1, "y1": Y1, "th1": TH1, "x2": X2, "y2": Y2, "th2": TH2, "vx1": VX1, "vy1": VY1, "w1": W1,
           "vx2": VX2, "vy2": VY2, "w2": W2}[name]] = value
    return y


def test_the_gear_pair_equations_27_28_written_out():
    k = 3e8
    table = np.full(8, k)
    y = gear_state(x1=1e-6, y1=-2e-6, th1=1e-5, x2=-1e-6, y2=3e-6, th2=2e-5, vx1=1e-3, vy1=2e-3, w1=180.0,
                   vx2=-1e-3, vy2=1e-3, w2=-66.0)
    dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
    torque, load = 80.0, 200.0
    gear_derivatives(gears(), table, NO_ERRORS, y, torque, load, dy, aux)
    d = CONFIG.dynamics
    s, c = math.sin(math.radians(20)), math.cos(math.radians(20))
    rb1, rb2 = CONFIG.pair.pinion.base_radius, CONFIG.pair.gear.base_radius
    delta = (y[X2] - y[X1]) * s + (y[Y2] - y[Y1]) * c + rb1 * y[TH1] + rb2 * y[TH2]  # eq. (28)
    ddelta = (y[VX2] - y[VX1]) * s + (y[VY2] - y[VY1]) * c + rb1 * y[W1] + rb2 * y[W2]
    force = k * delta + d.mesh_damping * ddelta
    j1 = d.pinion_inertia + MOTOR.rotor_inertia
    kb, cb = d.bearing_stiffness, d.bearing_damping
    assert aux.tolist() == pytest.approx([force, torque])
    np.testing.assert_allclose(dy[[X1, Y1, TH1, X2, Y2, TH2]], y[[VX1, VY1, W1, VX2, VY2, W2]])
    np.testing.assert_allclose([dy[VX1], dy[VY1], dy[W1], dy[VX2], dy[VY2], dy[W2]], [  # eq. (27)
        (force * s - kb * y[X1] - cb * y[VX1]) / d.pinion_mass,
        (force * c - kb * y[Y1] - cb * y[VY1]) / d.pinion_mass,
        (torque - MOTOR.friction * y[W1] - force * rb1) / j1,
        (-force * s - kb * y[X2] - cb * y[VX2]) / d.gear_mass,
        (-force * c - kb * y[Y2] - cb * y[VY2]) / d.gear_mass,
        (load - force * rb2) / d.gear_inertia], rtol=1e-10)  # the brake fully on: -omega_2 above 1 rad/s


def test_teeth_apart_or_pulling_carry_no_force_and_the_brake_fades_near_standstill():
    dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
    # delta < 0: apart
    gear_derivatives(gears(), np.full(8, 3e8), NO_ERRORS, gear_state(th1=-1e-5), 0.0, 100.0, dy, aux)
    assert aux[0] == 0.0
    # k = 0: nothing carries
    gear_derivatives(gears(), np.zeros(8), NO_ERRORS, gear_state(th1=1e-5), 0.0, 100.0, dy, aux)
    assert aux[0] == 0.0
    # pulling apart
    gear_derivatives(gears(), np.full(8, 3e8), NO_ERRORS, gear_state(th1=1e-7, w1=-500.0), 0.0, 100.0, dy, aux)
    assert aux[0] == 0.0
    gear_derivatives(gears(), np.full(8, 3e8), NO_ERRORS, gear_state(w2=-0.25), 0.0, 100.0, dy, aux)
    assert dy[W2] == pytest.approx(100.0 * 0.25 / CONFIG.dynamics.gear_inertia)  # a quarter of the brake
    gear_derivatives(gears(), np.full(8, 3e8), NO_ERRORS, gear_state(w2=0.5), 0.0, 100.0, dy, aux)
    assert dy[W2] == pytest.approx(-100.0 * 0.5 / CONFIG.dynamics.gear_inertia)  # it opposes either way


def test_a_gear_only_block_is_rk4_on_the_given_torque_with_the_load_ramping():
    table = np.full(16, 3e8)
    y = gear_state(th1=2e-6, w1=10.0, w2=-3.0)
    load = np.array([0.0, 50.0])
    out = np.zeros((2, OUTPUT_SIZE))
    dt = 1e-5
    reference = y.copy()
    drivetrain_block(GEAR_ONLY, np.zeros(6), np.zeros(7), gears(), table, NO_ERRORS, y, np.zeros(3), load, 0, 2, dt,
                     np.array([40.0, 42.0]), NO_LOAD, out)
    level = 0.0
    for step, torque in enumerate((40.0, 42.0)):
        def f(x):
            dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
            gear_derivatives(gears(), table, NO_ERRORS, x, torque, level, dy, aux)
            return dy
        reference = rk4(f, reference, dt)
        level = min(50.0, level + CONFIG.dynamics.load_ramp * dt)
        end, aux = np.zeros(STATE_SIZE), np.zeros(2)
        gear_derivatives(gears(), table, NO_ERRORS, reference, 42.0, level, end, aux)
        assert out[step, OUT_AX1] == pytest.approx(end[VX1], rel=1e-9)
        assert out[step, OUT_AY2] == pytest.approx(end[VY2], rel=1e-9)
        assert out[step, OUT_FORCE] == pytest.approx(aux[0], rel=1e-9)
        assert out[step, OUT_TORQUE] == torque and out[step, OUT_SPEED] == pytest.approx(reference[W1])
    np.testing.assert_allclose(y, reference, rtol=1e-10, atol=1e-15)
    assert load[0] == pytest.approx(2 * CONFIG.dynamics.load_ramp * dt)


def test_a_coupled_block_drives_the_pinion_with_the_motor_s_torque():
    table = np.full(16, 3e8)
    y = np.zeros(STATE_SIZE)
    y[:4] = [0.9, 0.1, 0.85, 0.05]
    supply = np.array([0.0, 60.0, 60.0])
    out = np.zeros((1, OUTPUT_SIZE))
    drivetrain_block(COUPLED, motor(), sine(), gears(), table, NO_ERRORS, y, supply, np.array([0.0, 0.0]), 0, 1, 1e-5,
                     np.zeros(1), NO_LOAD, out)
    fluxes = y[:4]
    assert out[0, OUT_TORQUE] == pytest.approx(motor_derivatives(motor(), *fluxes, 0.0, 0.0, 0.0)[4], rel=1e-9)
    assert supply[0] == pytest.approx(2 * math.pi * 60.0 * 1e-5)
    assert out[0, OUT_TORQUE] != 0.0 and y[W1] > 0.0


@pytest.mark.parametrize("supply, first_step", [(sine, 0), (pwm, 7)])
def test_many_motor_steps_with_inertia_are_rk4_on_fluxes_and_shaft_written_out(supply, first_step):
    fluxes = np.array([0.9, 0.1, 0.85, 0.05])
    state = np.concatenate([fluxes, [0.4, 60.0, 60.0]])
    dt, n, w, load, inertia, friction, drift = 2e-5, 20, 150.0, 30.0, 0.107, 0.01771, 40.0
    torque, speed, _ = motor_block(motor(), supply(), state, first_step, n, dt, w, load, inertia, friction, drift)
    theta = 0.4
    for k in range(n):
        u = step_voltage(supply(), (first_step + k) * dt, dt, theta, 60.0)

        def f(x, speed_now):
            d = motor_derivatives(motor(), *x, *u, speed_now)
            return np.array(d[:4]), (d[4] - load - friction * speed_now) / inertia + drift

        k1, a1 = f(fluxes, w)
        k2, a2 = f(fluxes + 0.5 * dt * k1, w + 0.5 * dt * a1)
        k3, a3 = f(fluxes + 0.5 * dt * k2, w + 0.5 * dt * a2)
        k4, a4 = f(fluxes + dt * k3, w + dt * a3)
        start = motor_derivatives(motor(), *fluxes, 0.0, 0.0, 0.0)[4]
        fluxes = fluxes + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        w = w + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        theta = (theta + 2 * math.pi * 60.0 * dt) % (2 * math.pi)
        assert speed[k] == pytest.approx(w, rel=1e-13)
        assert torque[k] == pytest.approx(0.5 * (start + motor_derivatives(motor(), *fluxes, 0, 0, 0)[4]), rel=1e-11)
    np.testing.assert_allclose(state[:4], fluxes, rtol=1e-13)
    assert state[S_THETA] == pytest.approx(theta, rel=1e-12)


def test_the_speed_prediction_s_load_follows_the_mesh_torque_through_a_50_ms_filter():
    dt, n = 1e-5, 100
    model = MotorModel(dt, start_from_standstill=False, pinion_inertia=0.005)
    first = model.advance(n, ShaftMeasurement(180.0, 50.0))
    state, index = model.state.copy(), model.step_index
    second = model.advance(n, ShaftMeasurement(181.0, 80.0))
    load = 50.0 + (n * dt / 0.05) * (80.0 - 50.0)
    drift = (181.0 - block_mean(first.speed)) / (n * dt)
    torque, speed, _ = motor_block(motor(), pwm(), state, index, n, dt, float(first.speed[-1]), load,
                                MOTOR.rotor_inertia + 0.005, MOTOR.friction, drift)
    np.testing.assert_array_equal(second.speed, speed)
    np.testing.assert_array_equal(second.torque, torque)
    assert model.step_index == 2 * n


def test_without_inertia_each_block_holds_the_measured_speed():
    held = MotorModel(1e-5)
    assert held.advance(3, None).speed.tolist() == [0.0] * 3  # nothing measured yet: at rest
    held.advance(3, ShaftMeasurement(120.0, 10.0))
    block = held.advance(3, ShaftMeasurement(125.0, 10.0))
    assert block.speed.tolist() == [125.0] * 3 and block.torque.shape == (3,)
    at_rest = MotorModel(1e-5, pinion_inertia=0.005)
    state, index = at_rest.state.copy(), at_rest.step_index
    _, speed, _ = motor_block(motor(), pwm(), state, index, 3, 1e-5, 0.0, 0.0, MOTOR.rotor_inertia + 0.005,
                           MOTOR.friction, 0.0)
    np.testing.assert_array_equal(at_rest.advance(3, None).speed, speed)


def test_supply_frequencies_from_0_to_twice_rated_and_steps_above_0_are_taken():
    model = MotorModel(1e-5)
    for frequency in (0.0, 0.5, 120.0):
        model.set_supply_frequency(frequency)
    with pytest.raises(ValueError, match="too coarse"):
        MotorModel(0.0)


def test_the_coupled_derivatives_are_the_motor_s_fluxes_and_the_gear_pair_on_its_torque():
    from drivetrain_model.gear_dynamics import _step_input, drivetrain_derivatives

    table = np.full(16, 3e8)
    y = gear_state(th1=2e-6, w1=150.0, w2=-55.0)
    y[:4] = [0.9, 0.1, 0.85, 0.05]
    dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
    drivetrain_derivatives(COUPLED, motor(), gears(), table, NO_ERRORS, y, 300.0, -100.0, 0.0, 20.0, dy, aux)
    d = motor_derivatives(motor(), *y[:4], 300.0, -100.0, y[W1])
    np.testing.assert_allclose(dy[:4], d[:4], rtol=1e-12)
    gear_only, aux2 = np.zeros(STATE_SIZE), np.zeros(2)
    gear_derivatives(gears(), table, NO_ERRORS, y, d[4], 20.0, gear_only, aux2)
    np.testing.assert_allclose(dy[4:], gear_only[4:], rtol=1e-12)
    supply = np.array([1.2, 55.0, 60.0])
    assert _step_input(COUPLED, pwm(), supply, 13, 1e-5) == pytest.approx(step_voltage(pwm(), 13e-5, 1e-5, 1.2, 55.0))
    assert _step_input(GEAR_ONLY, pwm(), supply, 13, 1e-5) == (0.0, 0.0)


def test_the_load_ramps_down_to_a_lower_setpoint_and_no_further():
    table = np.full(16, 3e8)
    load = np.array([50.0, 49.99])
    out = np.zeros((3, OUTPUT_SIZE))
    drivetrain_block(GEAR_ONLY, np.zeros(6), np.zeros(7), gears(), table, NO_ERRORS, gear_state(), np.zeros(3), load,
                     0, 3, 1e-5, np.zeros(3), NO_LOAD, out)
    assert load.tolist() == [49.99, 49.99]  # 400 N m/s x 10 us = 4 mN m per step: there after three steps
    load = np.array([50.0, 0.0])
    drivetrain_block(GEAR_ONLY, np.zeros(6), np.zeros(7), gears(), table, NO_ERRORS, gear_state(), np.zeros(3), load,
                     0, 3, 1e-5, np.zeros(3), NO_LOAD, out)
    assert load[0] == pytest.approx(50.0 - 3 * 400.0 * 1e-5) and load[1] == 0.0


def test_each_step_s_end_derivative_takes_the_next_step_s_torque():
    table = np.full(16, 3e8)
    torques = np.array([40.0, 42.0, 45.0])
    y = gear_state(th1=2e-6, w1=10.0, w2=-3.0)
    reference = y.copy()
    out = np.zeros((3, OUTPUT_SIZE))
    drivetrain_block(GEAR_ONLY, np.zeros(6), np.zeros(7), gears(), table, NO_ERRORS, y, np.zeros(3), np.zeros(2), 0, 3,
                     1e-5,
                     torques, NO_LOAD, out)
    dt = 1e-5
    for step, torque in enumerate(torques):
        def f(x, tq):
            dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
            gear_derivatives(gears(), table, NO_ERRORS, x, tq, 0.0, dy, aux)
            return dy
        # the kernel's first stage is the previous step's end derivative, taken with this step's torque
        reference = rk4(lambda x: f(x, torque), reference, dt)
        end = f(reference, torques[min(step + 1, 2)])
        for column, index in ((0, VX1), (1, VY1), (2, VX2), (3, VY2)):
            assert out[step, column] == pytest.approx(end[index], rel=1e-9), (step, column)
    np.testing.assert_allclose(y, reference, rtol=1e-10, atol=1e-15)


def test_damping_alone_does_not_push_where_nothing_carries_and_the_brake_fade_is_its_own_parameter():
    dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
    gear_derivatives(gears(), np.zeros(8), NO_ERRORS, gear_state(th1=1e-5, w1=50.0), 0.0, 0.0, dy, aux)
    assert aux[0] == 0.0  # touching and closing, but no pair able to carry
    gear_derivatives(gears(), np.full(8, 3e8), NO_ERRORS, gear_state(w2=5.0), 0.0, 100.0, dy, aux)
    assert dy[W2] == pytest.approx(-100.0 / CONFIG.dynamics.gear_inertia)  # full brake, backwards
    from drivetrain_model.parameters import GearDynamicsParameters

    slow_fade = gear_parameter_array(GearDynamicsParameters(load_fade_speed=2.0), CONFIG.motor, CONFIG.pair)
    gear_derivatives(slow_fade, np.full(8, 3e8), NO_ERRORS, gear_state(w2=-0.5), 0.0, 100.0, dy, aux)
    assert dy[W2] == pytest.approx(100.0 * 0.25 / CONFIG.dynamics.gear_inertia)  # 0.5 of 2 rad/s


def test_the_kernel_parameters_are_table_2_the_rotor_and_the_base_radii():
    from drivetrain_model.gear_dynamics import (G_COS, G_FRIC, G_J1, G_J2, G_KB, G_M1, G_M2, G_RB1, G_RB2,
                                                G_SIN)

    gp = gears()
    assert (gp[G_M1], gp[G_M2], gp[G_J2], gp[G_KB]) == (1.6, 4.14, 0.095, 1e9)
    assert gp[G_J1] == pytest.approx(0.005 + 0.102)
    alpha = math.radians(20)
    assert (gp[G_SIN], gp[G_COS]) == (pytest.approx(math.sin(alpha)), pytest.approx(math.cos(alpha)))
    assert (gp[G_RB1], gp[G_RB2]) == (pytest.approx(78.93e-3, abs=1e-5), pytest.approx(214.25e-3, abs=1e-5))
    assert gp[G_FRIC] == 0.01771 and gp.dtype == np.float64


def test_the_pwm_step_voltages_over_a_carrier_period_with_all_its_switchings():
    dt, theta, frequency = 1e-5, 0.7, 60.0
    for step in range(40):  # one 400 us carrier period: every leg switches twice in it
        t = 4e-4 + step * dt
        angle = theta + 2 * math.pi * frequency * step * dt
        alpha, beta = step_voltage(pwm(), t, dt, angle, frequency)
        ref_alpha, ref_beta = brute_step_voltage(t, dt, angle, frequency, points=2001)
        assert alpha == pytest.approx(ref_alpha, abs=0.6) and beta == pytest.approx(ref_beta, abs=0.6), step


@pytest.mark.parametrize("first", [3, 10, 17])  # carrier near its peak, crossing zero, near its trough
def test_a_coupled_block_is_rk4_on_motor_and_gears_together_with_the_inverter_stepping(first):
    from drivetrain_model.gear_dynamics import drivetrain_derivatives

    table = np.full(16, 3e8)
    y = gear_state(th1=2e-6, w1=150.0, w2=-55.0)
    y[:4] = [0.9, 0.1, 0.85, 0.05]
    supply = np.array([0.3, 55.0, 60.0])  # angle, frequency ramping toward 60 Hz
    load = np.array([100.0, 100.0])
    n, dt = 4, 1e-5
    out = np.zeros((n, OUTPUT_SIZE))
    reference, angle, frequency = y.copy(), 0.3, 55.0
    drivetrain_block(COUPLED, motor(), pwm(), gears(), table, NO_ERRORS, y, supply, load, first, n, dt, np.zeros(n),
                     NO_LOAD, out)
    for step in range(n):
        u = step_voltage(pwm(), (first + step) * dt, dt, angle, frequency)

        def f(x):
            dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
            drivetrain_derivatives(COUPLED, motor(), gears(), table, NO_ERRORS, x, *u, 0.0, 100.0, dy, aux)
            return dy

        reference = rk4(f, reference, dt)
        angle, frequency = advance_supply(pwm(), dt, angle, frequency, 60.0)
        assert out[step, OUT_SPEED] == pytest.approx(reference[W1], rel=1e-12)
        torque = motor_derivatives(motor(), *reference[:4], 0.0, 0.0, 0.0)[4]
        assert out[step, OUT_TORQUE] == pytest.approx(torque, rel=1e-10)
    np.testing.assert_allclose(y, reference, rtol=1e-11, atol=1e-16)
    assert supply.tolist() == pytest.approx([angle, frequency, 60.0])


def test_a_stall_is_a_slip_over_one_half_for_more_than_three_seconds_and_the_synchronous_speed_is_2_pi_f_over_p():
    from drivetrain_model.induction_motor import STALL_AFTER, STALL_SLIP, StallWatch

    model = MotorModel(CONFIG.dt, start_from_standstill=False)
    assert model.synchronous_speed == pytest.approx(2 * math.pi * 60.0 / 2)
    sync = model.synchronous_speed
    watch = StallWatch()
    slow = (1.0 - STALL_SLIP) * sync - 1.0
    assert not watch.update(0.0, slow, sync) and watch.slow_since == 0.0
    assert not watch.update(STALL_AFTER, slow, sync)  # exactly three seconds: not yet
    assert watch.update(STALL_AFTER + 0.01, slow, sync)
    assert not watch.update(4.0, (1.0 - STALL_SLIP) * sync + 1.0, sync) and watch.slow_since is None
    assert not watch.update(5.0, 0.0, 0.0)  # no supply, no stall
    assert not watch.update(9.0, slow, sync)  # the count starts again
    assert watch.slow_since == 9.0
    fresh = StallWatch()
    assert not fresh.update(1.0, 0.0, 0.5) and fresh.slow_since == 1.0  # 0.16 Hz supply, rotor at rest: counting


def test_zero_error_tables_give_the_ideal_pair_s_derivative_exactly():
    """The kernels with error tables (all zero) and without (None, the ideal pair's specialisation) agree."""
    y = gear_state(th1=2e-6, w1=150.0, w2=-55.0, x1=1e-7)
    table = np.full(16, 3e8)
    ideal, with_tables = np.zeros(STATE_SIZE), np.zeros(STATE_SIZE)
    aux = np.zeros(2)
    gear_derivatives(gears(), table, None, y, 40.0, 100.0, ideal, aux)
    gear_derivatives(gears(), table, np.zeros((5, 16)), y, 40.0, 100.0, with_tables, aux)
    np.testing.assert_array_equal(ideal, with_tables)


# --- manufacturing errors, load fluctuation and the extra outputs ------------------------------------
def periodic_lerp(row: np.ndarray, angle: float) -> float:
    """Linear interpolation of a uniform table over one revolution, written with numpy (the oracle)."""
    n = row.shape[0]
    return float(np.interp(angle % (2 * math.pi), np.arange(n + 1) * 2 * math.pi / n, np.append(row, row[0])))


def error_tables_for_test() -> np.ndarray:
    rng = np.random.default_rng(5)
    tables = rng.uniform(-2e-6, 2e-6, (5, 16))
    tables[2] = rng.uniform(-3e-3, 3e-3, 16)  # the mesh cycle's shift [rad], large enough to move k
    tables[3:] = rng.uniform(-5e-6, 5e-6, (2, 16))  # rates [m/rad]
    return tables


def test_the_error_tables_enter_the_deflection_its_rate_and_the_stiffness_lookup():
    errors = error_tables_for_test()
    table = np.linspace(2e8, 4e8, 16)
    p = gears()
    s, c, rb1, rb2 = p[G_SIN], p[G_COS], p[G_RB1], p[G_RB2]
    y = gear_state(th1=2.31 + 3e-5, w1=150.0, w2=-55.0, x1=1e-7, vy2=0.01)
    y[TH2] = -(rb1 * y[TH1] - 2e-5) / rb2  # the gear turned with the pinion, a 20 um deflection
    delta = (y[X2] - y[X1]) * s + (y[Y2] - y[Y1]) * c + rb1 * y[TH1] + rb2 * y[TH2]
    ddelta = (y[VX2] - y[VX1]) * s + (y[VY2] - y[VY1]) * c + rb1 * y[W1] + rb2 * y[W2]
    delta -= periodic_lerp(errors[0], y[TH1]) + periodic_lerp(errors[1], -y[TH2])
    ddelta -= periodic_lerp(errors[3], y[TH1]) * y[W1] - periodic_lerp(errors[4], -y[TH2]) * y[W2]
    k = periodic_lerp(table, y[TH1] - periodic_lerp(errors[2], y[TH1]))
    force = max(0.0, k * delta + p[G_CM] * ddelta)
    dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
    gear_derivatives(p, table, errors, y, 40.0, 100.0, dy, aux)
    assert delta > 0 and aux[0] == pytest.approx(force, rel=1e-9)
    assert dy[VX1] == pytest.approx((force * s - p[G_KB] * y[X1] - p[G_CB] * y[VX1]) / p[G_M1], rel=1e-9)
    ideal = np.zeros(2)
    gear_derivatives(p, table, None, y, 40.0, 100.0, np.zeros(STATE_SIZE), ideal)
    assert abs(ideal[0] - aux[0]) > 1e-3 * aux[0]  # the errors matter at this state


def test_the_brake_never_pulls_and_a_light_one_brakes_lightly():
    y, table = gear_state(w2=-5.0), np.full(8, 3e8)
    results = {}
    for load in (-5.0, 0.0, 0.5):
        dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
        gear_derivatives(gears(), table, NO_ERRORS, y, 0.0, load, dy, aux)
        results[load] = dy[W2]
    assert results[-5.0] == results[0.0] == 0.0
    assert results[0.5] == pytest.approx(0.5 / gears()[G_J2], rel=1e-12)


def test_a_gear_only_block_with_errors_and_a_fluctuating_load_is_rk4_on_them():
    errors, table = error_tables_for_test(), np.linspace(2e8, 4e8, 16)
    y = gear_state(th1=3e-5, w1=10.0, w2=-3.0, x1=2e-7, vx1=1e-3, y2=-1e-7, vy2=2e-3)  # in contact, errors or not
    load, added = np.array([30.0, 30.0]), np.array([5.0, -7.0, 2.0])
    torques = np.array([40.0, 42.0, 45.0])
    out = np.zeros((3, OUTPUT_SIZE))
    reference, dt = y.copy(), 1e-5
    drivetrain_block(GEAR_ONLY, np.zeros(6), np.zeros(7), gears(), table, errors, y, np.zeros(3), load, 0, 3, dt,
                     torques, added, out)

    def f(x, tq, level):
        dy, aux = np.zeros(STATE_SIZE), np.zeros(2)
        gear_derivatives(gears(), table, errors, x, tq, level, dy, aux)
        return dy, aux
    p = gears()
    for step, torque in enumerate(torques):
        reference = rk4(lambda x: f(x, torque, 30.0 + added[step])[0], reference, dt)
        nxt = min(step + 1, 2)
        end, aux = f(reference, torques[nxt], 30.0 + added[nxt])
        assert out[step, OUT_AX1] == pytest.approx(end[VX1], rel=1e-9)
        assert out[step, OUT_FORCE] == pytest.approx(aux[0], rel=1e-9)
        assert out[step, OUT_ANGLE] == reference[TH1]
        for column, (pos, vel) in zip((OUT_BEARING_X1, OUT_BEARING_Y1, OUT_BEARING_X2, OUT_BEARING_Y2),
                                      ((X1, VX1), (Y1, VY1), (X2, VX2), (Y2, VY2))):
            assert out[step, column] == pytest.approx(p[G_KB] * reference[pos] + p[G_CB] * reference[vel],
                                                      rel=1e-9, abs=1e-12), (step, column)
    np.testing.assert_allclose(y, reference, rtol=1e-10, atol=1e-15)


# --- the supply-frequency profile ---------------------------------------------------------------------
def test_a_supply_profile_is_linear_between_its_points_and_holds_at_its_ends():
    profile = SupplyProfile.parse("0:60, 5:60, 15:30")
    assert profile.points == ((0.0, 60.0), (5.0, 60.0), (15.0, 30.0)) and profile.highest == 60.0
    assert [profile.frequency_at(t) for t in (-1.0, 2.0, 10.0, 15.0, 99.0)] == [60.0, 60.0, 45.0, 30.0, 30.0]
    assert SupplyProfile.parse(" 1 : 20 ").frequency_at(0.0) == 20.0
    assert SupplyProfile(((0.0, 0.0), (1.0, 50.0))).highest == 50.0


@pytest.mark.parametrize("text, said", [
    ("soon", "a supply profile is 'time:frequency' pairs (s:Hz) separated by commas, e.g. '0:60, 5:60, 15:30'; "
             "got 'soon'"),
    ("0:60, 5", "a supply profile is 'time:frequency' pairs (s:Hz) separated by commas, e.g. '0:60, 5:60, "
                "15:30'; got '5'"),
    ("0:60, 0:50", "supply profile times must increase, got [0.0, 0.0]"),
    ("2:60, 1:50", "supply profile times must increase, got [2.0, 1.0]"),
    ("-1:60", "supply profile points are finite (time >= 0 s, frequency >= 0 Hz): ((-1.0, 60.0),)"),
    ("0:-1", "supply profile points are finite (time >= 0 s, frequency >= 0 Hz): ((0.0, -1.0),)"),
    ("0:nan", "supply profile points are finite"), ("inf:5", "supply profile points are finite"),
])
def test_a_supply_profile_that_cannot_be_followed_is_refused_with_the_reason(text, said):
    with pytest.raises(ValueError) as refusal:
        SupplyProfile.parse(text)
    assert str(refusal.value).startswith(said), str(refusal.value)
    with pytest.raises(ValueError) as empty:
        SupplyProfile(())
    assert str(empty.value) == "a supply profile needs at least one (time, frequency) point"


def test_the_motor_follows_a_profile_from_the_next_block_and_a_setpoint_ends_it():
    model = MotorModel(1e-5, supply_frequency=60.0, start_from_standstill=False, pinion_inertia=0.005)
    model.advance(500, None)
    model.set_supply_profile(SupplyProfile.parse("0:60, 0.01:50"))
    targets = []
    for _ in range(3):
        model.advance(500, ShaftMeasurement(180.0, 80.0))
        targets.append(model.state[S_TARGET])
    assert targets == [60.0, pytest.approx(55.0), pytest.approx(50.0)]  # blocks start at 0, 5, 10 ms of it
    model.set_supply_frequency(40.0)
    model.advance(500, ShaftMeasurement(180.0, 80.0))
    assert model.state[S_TARGET] == 40.0
    with pytest.raises(ValueError, match=r"supply frequency must lie in \[0, 120\] Hz, got 130"):
        model.set_supply_profile(SupplyProfile.parse("0:60, 1:130"))
