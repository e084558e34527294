"""Labelled accelerometer signatures from the simulator, for calibrating and evaluating the detector.

The detector itself never imports the simulator; these scripts do, to generate what the graph would publish:
the same co-simulation as motor_node + gear_sim_node (5 ms blocks), the same 20 kHz accelerometer chain. One
healthy start-up per operating point, then every fault branched from that settled state.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from gear_sim_node.accelerometer import Accelerometer
from gear_sim_node.drivetrain import Cosimulation, DrivetrainConfig, rated_load_torque
from gear_sim_node.faults import STAGES, Fault, FaultType

OUTPUT_RATE = 20000.0
CHANNEL = 1  # pinion y, as the paper analyses
ALL_FAULTS = [Fault()] + [Fault(t, s) for t in FaultType if t is not FaultType.HEALTHY for s in STAGES[t]]


@dataclass(frozen=True)
class OperatingPoint:
    supply_frequency: float  # [Hz]
    load_fraction: float  # of the rated load torque


@dataclass(frozen=True)
class Recording:
    point: OperatingPoint
    fault: Fault
    accel: np.ndarray  # (n,) pinion y at OUTPUT_RATE [m/s^2], noise free
    speed: np.ndarray  # (n,) pinion speed at OUTPUT_RATE [rad/s] (what motor/speed gives, finer)
    peak_mesh_force: float  # [N] the simulator's largest mesh force over the recording (reports only)


def label(fault: Fault) -> str:
    return "healthy" if fault.type is FaultType.HEALTHY else f"{fault.type.value}_{fault.stage}"


def record(point: OperatingPoint, faults=ALL_FAULTS, seconds: float = 3.0, settle: float = 3.5,
           transient: float = 0.3) -> list[Recording]:
    config = DrivetrainConfig()
    block = 500
    blocks_of = lambda s: int(round(s * config.integration_rate / block))  # noqa: E731
    sim = Cosimulation(config, Fault(), point.load_fraction * rated_load_torque(config.pair),
                       point.supply_frequency, block)
    sensor = Accelerometer(config.integration_rate, OUTPUT_RATE, 1)
    # the supply ramps at 30 Hz/s from standstill: give it the time
    settle = max(settle, point.supply_frequency / config.inverter.frequency_ramp + 1.5)
    sensor.process(sim.advance(blocks_of(settle)).accelerations[:, [CHANNEL]])
    recordings = []
    decimation = sensor.decimation
    for fault in faults:
        branch, branch_sensor = copy.deepcopy(sim), copy.deepcopy(sensor)
        if fault != Fault():
            branch.gears.set_fault(fault)
        branch_sensor.process(branch.advance(blocks_of(transient)).accelerations[:, [CHANNEL]])
        out = branch.advance(blocks_of(seconds))
        accel = branch_sensor.process(out.accelerations[:, [CHANNEL]])[:, 0]
        speed = out.pinion_speed.reshape(-1, decimation).mean(axis=1)
        recordings.append(Recording(point, fault, accel, speed, float(out.mesh_force.max())))
    return recordings


def windows(recording: Recording, length: float = 1.0, overlap: float = 0.5):
    """(accel window, mean shaft frequency [Hz]) pairs."""
    n = int(length * OUTPUT_RATE)
    step = int(n * (1 - overlap))
    for start in range(0, recording.accel.shape[0] - n + 1, step):
        yield (recording.accel[start:start + n],
               float(recording.speed[start:start + n].mean() / (2 * math.pi)))


def add_noise(samples: np.ndarray, snr_db: float, rng: np.random.Generator) -> np.ndarray:
    """White noise at ``snr_db`` below the window's own power (inf: none)."""
    if math.isinf(snr_db):
        return samples
    power = float(np.mean((samples - samples.mean()) ** 2))
    return samples + rng.normal(0.0, math.sqrt(power / 10 ** (snr_db / 10)), samples.shape)


def operating_grid(frequencies, load_fractions) -> list[OperatingPoint]:
    return [OperatingPoint(f, load) for f in frequencies for load in load_fractions]


def featurize(recordings: list[Recording], snr_db: float, seed: int, use_speed: bool = True):
    """Features of every window of every recording, the healthy recording's windows giving the baseline.

    Yields (label, WindowFeatures) pairs. Noise is drawn per window from ``seed``.
    """
    from fault_detector_node.analysis import analyse_window, learn_baseline

    rng = np.random.default_rng(seed)
    healthy = next(r for r in recordings if r.fault == Fault())
    base_windows = [(add_noise(w, snr_db, rng), fr) for w, fr in windows(healthy)]
    baseline = learn_baseline([w for w, _ in base_windows], OUTPUT_RATE, [fr for _, fr in base_windows])
    for recording in recordings:
        for w, fr in windows(recording):
            features, _ = analyse_window(add_noise(w, snr_db, rng), OUTPUT_RATE, fr if use_speed else None,
                                         baseline=baseline)
            yield label(recording.fault), features
