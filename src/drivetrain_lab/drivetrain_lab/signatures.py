"""Labelled accelerometer signatures from the simulator, for calibrating and evaluating the detector.

The detector never imports the simulator; the lab does, to generate what the graph would publish: the same
co-simulation as motor_node + gear_sim_node (``drivetrain_model.cosimulation``, the same exchange objects and
accelerometers). One healthy start-up per operating point, then every fault branched from that settled state.
The features come from the detector's own ``WindowMonitor``, fed the streams as the live node is fed them.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Iterator

import numpy as np

from drivetrain_model.cosimulation import Cosimulation
from drivetrain_model.description import DrivetrainDescription
from drivetrain_model.faults import ALL_FAULTS, Fault
from drivetrain_model.parameters import CurrentSensorParameters, SensorParameters
from drivetrain_ros import topics
from drivetrain_ros.waveform import Waveform
from fault_detector_node.analysis import AnalysisSettings, WindowFeatures
from fault_detector_node.classifier import FaultClassifier, Verdict
from fault_detector_node.current_signature import CurrentSignature, current_signature
from fault_detector_node.labels import FaultLabel
from fault_detector_node.monitor import SpeedHistory, WindowMonitor

OUTPUT_RATE = SensorParameters().output_rate
CURRENT_RATE = CurrentSensorParameters().output_rate
CHANNEL = topics.ACCELERATION_CHANNELS[1]  # pinion y, as the paper analyses
WINDOW, OVERLAP = 1.0, 0.5  # [s], [-]: the detector node's defaults
ANALYSIS = AnalysisSettings()  # the paper machine's pair, on which the signatures are simulated


def label(fault: Fault) -> FaultLabel:
    return FaultLabel(fault.type.value, fault.stage)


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
    current: np.ndarray  # (n,) phase a's stator current at CURRENT_RATE [A], through the machine's probes


def record(point: OperatingPoint, faults=ALL_FAULTS, seconds: float = 3.5, settle: float = 3.5,
           transient: float = 0.3, description: DrivetrainDescription | None = None) -> list[Recording]:
    """``seconds`` of every fault at ``point``, each ``transient`` after it was switched on. The first window of
    a stream has no verdict (its speed history is unknown): 3.5 s give five judged 1 s windows. ``description``:
    the machine (None: the ideal paper machine), with its current probes; its accelerometers stay ideal (noise
    is added per recording)."""
    description = description or DrivetrainDescription()
    if description.current_sensor.output_rate != CURRENT_RATE:
        raise ValueError(f"the recordings' currents are taken at {CURRENT_RATE:g} Hz")
    config = description.drivetrain
    sim = Cosimulation(config, Fault(), point.load_fraction * config.rated_load_torque, point.supply_frequency,
                       current_sensor=description.current_sensor)
    # the supply ramps at 30 Hz/s from standstill: give it the time
    sim.advance(sim.blocks_of(max(settle, point.supply_frequency / config.inverter.frequency_ramp + 1.5)))
    decimation = int(round(config.integration_rate / OUTPUT_RATE))
    column = topics.ACCELERATION_CHANNELS.index(CHANNEL)
    recordings = []
    for fault in faults:
        branch = copy.deepcopy(sim)
        branch.gears.request_fault(description.cracks.of(fault))
        branch.advance(branch.blocks_of(transient))
        out = branch.advance(branch.blocks_of(seconds))
        speed = out.fine.pinion_speed.reshape(-1, decimation).mean(axis=1)
        recordings.append(Recording(point, fault, out.samples[:, column], speed, float(out.fine.mesh_force.max()),
                                    out.currents[:, 0]))
    return recordings


def operating_grid(frequencies, load_fractions) -> list[OperatingPoint]:
    return [OperatingPoint(f, load) for f in frequencies for load in load_fractions]


def noisy(recording: Recording, snr_db: float, rng: np.random.Generator) -> np.ndarray:
    """The recording with white sensor noise ``snr_db`` below its own power (inf: none)."""
    if math.isinf(snr_db):
        return recording.accel
    power = float(np.mean((recording.accel - recording.accel.mean()) ** 2))
    return recording.accel + rng.normal(0.0, math.sqrt(power / 10 ** (snr_db / 10)), recording.accel.shape)


def monitor_events(accel: np.ndarray, speed: np.ndarray, monitor: WindowMonitor):
    """Feed one recording's streams to ``monitor`` as the live node is fed: speed first, then the samples."""
    history = SpeedHistory()
    history.add(Waveform(speed[:, None], OUTPUT_RATE, 0, topics.SPEED_CHANNELS, ("rad/s",), 0))
    block = Waveform(accel[:, None], OUTPUT_RATE, 0, (CHANNEL,), ("m/s^2",), 0)
    return monitor.add(block, history)


def current_windows(recording: Recording, noise_std: float,
                    rng: np.random.Generator | None) -> Iterator[CurrentSignature]:
    """The current's signature over every window the detector would take of the recording (after its first, as
    ``featurize``), with white probe noise of ``noise_std`` [A] drawn from ``rng``."""
    current = recording.current + (rng.normal(0.0, noise_std, recording.current.shape) if noise_std else 0.0)
    n, step = int(WINDOW * CURRENT_RATE), int(WINDOW * (1 - OVERLAP) * CURRENT_RATE)
    ratio = OUTPUT_RATE / CURRENT_RATE  # speed samples per current sample
    for first in range(step, current.shape[0] - n + 1, step):
        fr = float(recording.speed[int(first * ratio):int((first + n) * ratio)].mean() / (2 * math.pi))
        signature = current_signature(current[first:first + n], CURRENT_RATE, fr)
        if signature is not None:
            yield signature


def featurize(recordings: list[Recording], snr_db: float, seed: int, classifier: FaultClassifier | None = None
              ) -> Iterator[tuple[FaultLabel, WindowFeatures, Verdict | None]]:
    """(label, features, verdict) of every window the detector judges, of every recording.

    The baseline is what the live node learns from the start of the healthy recording (its first steady
    windows); every recording, the healthy one included, is then judged with it. Noise is drawn per recording
    from ``seed``. Without a classifier (calibration) the verdicts are None.
    """
    settings = ANALYSIS
    rng = np.random.default_rng(seed)
    streams = [(r, noisy(r, snr_db, rng)) for r in recordings]
    healthy, accel = next((r, a) for r, a in streams if r.fault == Fault())
    learner = WindowMonitor(WINDOW, OVERLAP, CHANNEL, settings, classifier)
    monitor_events(accel, healthy.speed, learner)
    for recording, accel in streams:
        monitor = WindowMonitor(WINDOW, OVERLAP, CHANNEL, settings, classifier, baseline=learner.baseline)
        for event in monitor_events(accel, recording.speed, monitor):
            if event.report is not None and not event.unjudged:
                features, verdict = event.report
                yield label(recording.fault), features, verdict
