"""Speed of the coupled PWM-resolved drivetrain model (inverter + motor + 6-DOF gear pair).

Prints:
  real_time_factor: simulated seconds per wall second, after JIT compilation, one core (numba is serial here),
                    the median of five 1 s runs
  ns_per_step: wall time of one coupled integration step (inverter + motor + gear pair, RK4) [ns]
  speedup_vs_scipy: wall time of scipy.integrate.solve_ivp (RK45) on the same equations over the same 20 ms,
                    divided by the numba kernel's; the two trajectories are checked to agree first
  cold_start_seconds / cached_start_seconds: first call in a fresh process, without and with numba's cache

The scipy reference runs the kernels' own derivative functions as plain Python (``.py_func``), so both
integrate exactly the same equations; the inverter voltage is the same per-step average in both. RK45 at
rtol 1e-8 is the more accurate of the two: the relative RMS difference of the pinion's y acceleration over the
20 ms is the fixed 10 us RK4 step's own error, mostly the phase of the mesh resonances rung by the stiffness
steps. Measured: 1.4-2.2 % at 100 kHz (depending on the 20 ms taken), 0.20 % at 200 kHz, 0.09 % at 400 kHz
(spectral line levels move by under
1 % between 100 and 200 kHz, see tests/test_dynamics.py). The check below fails above 5 %.
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

from drivetrain_model.drivetrain import CoupledDrivetrain
from drivetrain_model.gear_dynamics import COUPLED, OUT_AY1, VY1, drivetrain_derivatives, gear_parameter_array
from drivetrain_model.inverter import step_voltage
from drivetrain_model.parameters import DrivetrainConfig

CONFIG = DrivetrainConfig()


def steady_drivetrain() -> CoupledDrivetrain:
    drive = CoupledDrivetrain(CONFIG)
    drive.advance(int(3.5 * CONFIG.integration_rate))
    return drive


def real_time_factor(drive: CoupledDrivetrain, seconds: float = 1.0, runs: int = 5) -> float:
    """The median over ``runs`` consecutive runs of ``seconds`` each: this machine is a VM whose neighbours
    slow single runs by up to a fifth."""
    steps = int(seconds * CONFIG.integration_rate)
    factors = []
    for _ in range(runs):
        start = time.perf_counter()
        drive.advance(steps)
        factors.append(seconds / (time.perf_counter() - start))
    return statistics.median(factors)


def scipy_reference(drive: CoupledDrivetrain, steps: int):
    """solve_ivp on the same right-hand side, from the same state; returns (wall time, pinion y acceleration)."""
    dt = CONFIG.dt
    y0 = drive.state.copy()
    theta0, frequency = drive.supply[0], drive.supply[1]
    load = drive.load_torque
    first = drive.step_index
    two_pi = 2.0 * np.pi
    voltage = step_voltage.py_func
    derivatives = drivetrain_derivatives.py_func
    mp, ip, table = drive.motor_array, drive.inverter_array, drive.stiffness.stiffness
    errors = drive.transmission_errors
    gp = gear_parameter_array(CONFIG.dynamics, CONFIG.motor, CONFIG.pair)
    aux = np.empty(2)

    def rhs(t, y):
        k = min(int(t / dt), steps - 1)  # the integration step this instant belongs to
        u_ds, u_qs = voltage(ip, (first + k) * dt, dt, (theta0 + two_pi * frequency * k * dt) % two_pi, frequency)
        dy = np.empty_like(y)
        derivatives(COUPLED, mp, gp, table, errors, y, u_ds, u_qs, 0.0, load, dy, aux)
        return dy

    t_eval = np.arange(1, steps + 1) * dt
    start = time.perf_counter()
    solution = solve_ivp(rhs, (0.0, steps * dt), y0, method="RK45", t_eval=t_eval, max_step=dt, rtol=1e-8,
                         atol=1e-12)
    wall = time.perf_counter() - start
    accel = np.array([rhs(t, y)[VY1] for t, y in zip(solution.t, solution.y.T)])
    return wall, accel


def kernel_run(drive: CoupledDrivetrain, steps: int):
    state, supply, load, index = drive.state.copy(), drive.supply.copy(), drive.load.copy(), drive.step_index
    walls = []
    for _ in range(7):
        drive.state[:], drive.supply[:], drive.load[:], drive.step_index = state, supply, load, index
        start = time.perf_counter()
        out = drive.advance(steps)
        walls.append(time.perf_counter() - start)
    return statistics.median(walls), out.data[:, OUT_AY1]


START_SNIPPET = """
import time
start = time.perf_counter()
from drivetrain_model.drivetrain import CoupledDrivetrain
CoupledDrivetrain().advance(100)
print(time.perf_counter() - start)
"""


def start_seconds() -> tuple[float, float]:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        runs = [float(subprocess.run([sys.executable, "-c", START_SNIPPET], env=env, check=True,
                                     capture_output=True, text=True).stdout) for _ in range(2)]
    return runs[0], runs[1]


def main():
    drive = steady_drivetrain()
    rtf = real_time_factor(drive)
    steps = int(0.02 * CONFIG.integration_rate)
    scipy_wall, scipy_accel = scipy_reference(drive, steps)
    kernel_wall, kernel_accel = kernel_run(drive, steps)
    disagreement = np.sqrt(np.mean((kernel_accel - scipy_accel) ** 2)) / np.sqrt(np.mean(scipy_accel ** 2))
    if disagreement > 0.05:
        raise SystemExit(f"numba kernel and solve_ivp disagree: relative RMS difference {disagreement:.3g}")
    cold, cached = start_seconds()
    print(f"real_time_factor: {rtf:.1f}")
    print(f"ns_per_step: {1e9 / (rtf * CONFIG.integration_rate):.0f}")
    print(f"speedup_vs_scipy: {scipy_wall / kernel_wall:.0f}")
    print(f"scipy_agreement_relative_rms: {disagreement:.2e}")
    print(f"cold_start_seconds: {cold:.2f}")
    print(f"cached_start_seconds: {cached:.2f}")


if __name__ == "__main__":
    main()
