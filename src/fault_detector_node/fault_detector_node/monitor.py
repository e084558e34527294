"""Stream-to-window logic shared by the live node, the offline bag replay and the calibration (no rclpy here).

Collects validated blocks of one stream, notices gaps and rate changes, cuts overlapping windows, computes
their features, learns the phase-portrait baseline from the first steady windows that look healthy, and
classifies them. Without a classifier (calibration, which fits one) every window's features are reported with no
verdict, and the baseline is learned from the first steady windows: the caller declares the stream's start
healthy. When the operator declares the machine healthy (``declare_healthy``), the next steady windows become
its own baseline (``baseline.MachineBaseline``), and detection is relative to it from then on: the features'
distance from its healthy windows, and a tooth's departure from its healthy pinion average over the last judged
windows (``tooth_trend``).
"""
from __future__ import annotations

import bisect
import dataclasses
import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .analysis import (MIN_WINDOW_SAMPLES, AnalysisSettings, Baseline, SpeedFit, Unanalysable, WindowFeatures,
                       analyse_window, learn_baseline, speed_fit)
from .baseline import FeatureBaseline, MachineBaseline, learn_machine_baseline
from .classifier import FaultClassifier, Verdict
from .current_signature import CurrentSignature, current_signature
from .labels import VerdictKind
from .order_tracking import AngleGrid, angle_grid
from .stream_lag import MAX_LAG, RawWindow, learn_lag
from .tooth_change import CHANGE_THRESHOLD, ToothChange, tooth_change
from .tooth_trend import Departure, ToothSignatures, ToothTrend, pinion_turns, signature
from .type_vote import TypeVote


class StreamHistory:
    """The last seconds of one channel of a stream (the motor's speed, a stator current), to look up what it did
    over a window.

    It holds one run's stream (a new run id starts it again) in time order: a block that starts before the
    last one ended also starts it again, and at most ``max_blocks`` blocks are kept whatever their stamps say.
    """

    def __init__(self, name: str, keep: float = 30.0, max_blocks: int = 12000, channel: int = 0):
        self.name, self.keep, self.max_blocks, self.channel = name, keep, max_blocks, channel
        self._blocks = []  # (time of first sample [s], rate, samples)
        self._run: int | None = None

    def __len__(self) -> int:
        return len(self._blocks)

    def add(self, block) -> str:
        """Take one validated block; returns what was wrong with it in words ("" when nothing)."""
        start = block.first_sample_index / block.sample_rate
        problem = ""
        if block.run_id != self._run:
            if self._run is not None:
                problem = (f"{self.name} stream of run {block.run_id} after run {self._run}: {self.name} history "
                           "restarts")
            self._blocks, self._run = [], block.run_id
        elif self._blocks:
            last_start, last_rate, last = self._blocks[-1]
            end = last_start + last.shape[0] / last_rate
            if start < end - 0.5 / block.sample_rate:
                problem = (f"{self.name} stream went back from {end:.3f} s to {start:.3f} s: {self.name} history "
                           "restarts")
                self._blocks = []
        self._blocks.append((start, block.sample_rate, block.samples[:, self.channel]))
        while self._blocks and (self._blocks[-1][0] - self._blocks[0][0] > self.keep
                                or len(self._blocks) > self.max_blocks):
            self._blocks.pop(0)
        return problem

    def lags(self, t: float) -> bool:
        """Whether the stream has begun but not yet reached time ``t`` [s] (within half a sample)."""
        if not self._blocks:
            return False
        start, rate, samples = self._blocks[-1]
        return start + samples.shape[0] / rate < t - 0.5 / rate

    def _around(self, t0: float, t1: float) -> list:
        """The blocks from the last one starting at or before t0 to the first starting at or after t1: every
        sample in [t0, t1] and the nearest either side lie in them (the blocks are in time order)."""
        first = max(bisect.bisect_right(self._blocks, t0, key=lambda b: b[0]) - 1, 0)
        return self._blocks[first:bisect.bisect_left(self._blocks, t1, key=lambda b: b[0]) + 1]

    def samples(self, t0: float, t1: float) -> tuple[np.ndarray, np.ndarray]:
        """(times [s], values) of the samples that cover [t0, t1]: those inside, the last at or before t0 and the
        first at or after t1 (where there are such)."""
        blocks = self._around(t0, t1)
        if not blocks:
            return np.empty(0), np.empty(0)
        t = np.concatenate([start + np.arange(samples.shape[0]) / rate for start, rate, samples in blocks])
        w = np.concatenate([samples for _, _, samples in blocks])
        first, last = np.searchsorted(t, t0, "right") - 1, np.searchsorted(t, t1, "left") + 1
        keep = slice(max(first, 0), min(last, t.shape[0]))
        return t[keep], w[keep]

    def window(self, t0: float, t1: float) -> tuple[np.ndarray, float] | None:
        """(the samples in [t0, t1), their rate) where the stream covers that span at one rate without a gap;
        None where it does not (yet)."""
        blocks = [b for b in self._around(t0, t1) if b[0] < t1 and b[0] + b[2].shape[0] / b[1] > t0]
        if not blocks or any(rate != blocks[0][1] for _, rate, _ in blocks):
            return None
        rate = blocks[0][1]
        t = np.concatenate([start + np.arange(samples.shape[0]) / rate for start, _, samples in blocks])
        inside = (t >= t0 - 0.5 / rate) & (t < t1 - 0.5 / rate)
        if np.count_nonzero(inside) != int(round((t1 - t0) * rate)):
            return None
        return np.concatenate([samples for _, _, samples in blocks])[inside], rate


def current_history(window: float) -> StreamHistory:
    """Phase a of the stator currents (``topics.CURRENT_CHANNELS``), where a window's current evidence is read: two
    windows and 5 s more, since the current stream arrives ahead of the accelerometer windows it is read for."""
    return StreamHistory("current", keep=2 * window + 5.0)


class SpeedHistory(StreamHistory):
    """The motor's speed stream, to look up a window's mean shaft frequency and its speed samples."""

    def __init__(self, keep: float = 30.0, max_blocks: int = 12000):
        super().__init__("speed", keep, max_blocks)
        self._grid: tuple = (None, None)  # (what it was asked for, the last AngleGrid or ValueError)

    def add(self, block) -> str:
        self._grid = (None, None)
        return super().add(block)

    def angle_grid(self, t0: float, t1: float, n: int, sample_rate: float, lag: float = 0.0) -> AngleGrid:
        """The ``order_tracking.AngleGrid`` of the window of ``n`` samples at ``sample_rate`` over [t0, t1), whose
        vibration lags the speed stream by ``lag`` [s], from the speed samples covering it: the last one asked for
        is kept until the next block, since every channel of a stream asks for the same. ValueError where the shaft
        does not turn forward over the window."""
        key = (t0, t1, n, sample_rate, lag)
        if self._grid[0] != key:
            times, speeds = self.samples(t0 - lag, t1 - lag)
            try:
                self._grid = (key, angle_grid(n, sample_rate, t0, times, speeds, lag))
            except ValueError as error:
                self._grid = (key, error)
        if isinstance(self._grid[1], ValueError):
            raise self._grid[1]
        return self._grid[1]

    def shaft_frequency(self, t0: float, t1: float) -> float | None:
        """Mean shaft frequency [Hz] over [t0, t1), if the speed samples cover most of it."""
        values, covered = [], 0.0
        for start, rate, samples in self._around(t0, t1):
            if start >= t1 or start + samples.shape[0] / rate <= t0:
                continue
            t = start + np.arange(samples.shape[0]) / rate
            inside = (t >= t0) & (t < t1)
            values.append(samples[inside])
            covered += inside.sum() / rate
        if covered < 0.8 * (t1 - t0):
            return None
        return float(np.concatenate(values).mean() / (2 * np.pi))


ORDER_TRACKED = "speed, order-tracked"  # WindowFeatures.shaft_frequency_source of a window resampled in angle
STEADY = 0.01  # relative change of the shaft frequency between windows below which the speed is steady
# The fault types come from steady running (the classifier's calibration), a fluctuating load and the supply sweeps
# of docs/machine_evaluation.md (the shaft speed changing by up to 5 % per second). A motor starting from rest
# speeds up by about 45 % per second, and the window that straddles the end of its ramp holds the start's torque
# transient, which no calibration has seen: there the classifier named TFF 2 a root fracture (stage 2, 0.89).
RUNNING_ACCELERATION = 0.1  # [1/s] the shaft speed's relative change per second above which no type is named
MAX_WINDOW_SAMPLES = 10**7  # a window longer than this (a bogus sample rate) is not buffered
# A shaft frequency from the speed stream is taken when the mesh comb bears it out (analysis.SpeedFit): some
# harmonic stands COMB_OVER_FLOOR_DB over the spectrum's median, the best harmonics stand COMB_OVER_HALFWAY_DB over
# the lines halfway between them (not so at twice the truth), the best odd harmonic is no more than ODD_COMB_DB
# under the best (far more at half the truth), and the comb sum peaks within COMB_OFFSET of it, or two bins at the
# highest harmonic that counts where the lines resolve no better (a speed a few tenths of a per cent off misses
# the high harmonics). Chosen on 396 windows of the simulator (45 and 60 Hz,
# 35 and 90 % load, every fault, no noise, 20 and 10 dB SNR): at the true speed none is refused (worst: 12.6 dB,
# 13.0 dB, -8.2 dB, 0.11 %); twice, half, 2 % and 0.5 % off are refused in 100, 99.5, 100 and 100 % of them
# (docs/robustness.md).
COMB_OVER_FLOOR_DB = 6.0
COMB_OVER_HALFWAY_DB = 11.0
ODD_COMB_DB = -15.0
COMB_OFFSET = 0.0025
OFFSET_BINS = 2.0  # nor further than two spectral bins at the highest harmonic that counts (what a line resolves)
# The halfway contrast is the machine's as much as the speed's: a housing resonance between two mesh harmonics
# raises the sidebands' floor halfway between them. On small_50hz_realistic (seed 1) the true speed gives 3.8-11.4
# dB (median 7.1) in 199 windows, twice it up to 5.2 dB, while paper_realistic at twice the speed reaches 19 dB;
# no one threshold tells the two apart on every machine (docs/robustness.md). The odd harmonics' level is the
# machine's too: Kahraman and Singh's pair, its second mesh harmonic on its resonance, has the first and third 24 dB
# under it at the true speed (docs/outside_evaluation.md). So the operator's declaration of a healthy period vouches
# for the speed stream's fit too: the declared windows are not held to either contrast, and afterwards the machine's
# own threshold for each is its declared windows' lowest less COMB_MARGIN_DB, where that is under the default
# (COMB_OVER_HALFWAY_DB, ODD_COMB_DB).
COMB_MARGIN_DB = 3.0
# A broken tooth fills the halfway lines too (paper_realistic's TRF 4 under the 60-50-60 Hz sweep: 10-16 of 59
# windows refused so), but a stream that has fitted the comb and goes on without a jump cannot have doubled or
# halved: the two contrasts are held at a run's first window, and where the stream's speed jumps by more than
# STREAM_JUMP from the last window it fitted (a sweep moves it about 2.5 % between windows; twice or half the truth,
# 50-100 %).
STREAM_JUMP = 0.25


def speed_misfit(fit: SpeedFit, fr: float, over_halfway_db: float = COMB_OVER_HALFWAY_DB,
                 odd_db: float = ODD_COMB_DB) -> str:
    """Why the speed stream's shaft frequency ``fr`` does not fit the window's mesh comb; "" when it does. The mesh
    harmonics are held to stand ``over_halfway_db`` over the lines halfway between them, and the best odd one to
    stand no more than ``-odd_db`` under the best (-inf: not held)."""
    if fit.best_db < COMB_OVER_FLOOR_DB:
        return f"no mesh harmonic of the speed stream's {fr:.2f} Hz stands over the spectrum ({fit.best_db:.0f} dB)"
    if fit.over_halfway_db < over_halfway_db:
        return (f"the speed stream's {fr:.2f} Hz does not fit the signal: the lines halfway between its mesh "
                f"harmonics are as strong ({fit.over_halfway_db:.0f} dB under them, {over_halfway_db:.0f} dB "
                "expected), as at twice the true speed")
    if fit.odd_db < odd_db:
        return (f"the speed stream's {fr:.2f} Hz does not fit the signal: its odd mesh harmonics are empty "
                f"({-fit.odd_db:.0f} dB under the best, {-odd_db:.0f} dB at most expected), as at half the true speed")
    if fit.offset > max(COMB_OFFSET, OFFSET_BINS * fit.resolved):
        return (f"the speed stream's {fr:.2f} Hz does not fit the signal: the mesh harmonics sit "
                f"{100 * fit.offset:.2f} % away from it")
    return ""


def declared_contrast(contrasts, default: float) -> float | None:
    """The contrast [dB] of the speed stream's fit (the halfway or the odd one) a machine's later windows are held
    to, from its declared windows' (nan where a window's speed came from the signal): their lowest less
    COMB_MARGIN_DB where that is under ``default``; None (the default holds) where it is not, or no declared window
    read one."""
    read = [c for c in contrasts if math.isfinite(c)]
    if not read or min(read) - COMB_MARGIN_DB >= default:
        return None
    return float(min(read) - COMB_MARGIN_DB)


@dataclass(frozen=True)
class DeclaredWindow:
    """A window of the declared healthy period, as analysed and as it arrived."""

    analysed: np.ndarray  # the samples analysed (in orders where the speed stream covered the window)
    shaft_frequency: float | None  # [Hz]
    features: WindowFeatures
    average: np.ndarray  # its pinion's synchronous average
    fit: SpeedFit | None  # the speed stream's fit to it, where it was read
    raw: RawWindow


@dataclass
class MonitorEvent:
    problem: str = ""  # what went wrong with the stream, if anything
    report: Optional[tuple[WindowFeatures, Optional[Verdict]]] = None  # no verdict without a classifier
    window_start: int = 0
    window_samples: int = 0
    unjudged: str = ""  # why the window cannot be judged (the speed is changing, ...); "" when it can
    signals: Optional[dict] = None  # analyse_window's spectrum, TSA, velocity and displacement; None if unanalysable
    learned: Optional[MachineBaseline] = None  # the machine's baseline, complete with this window
    current: Optional[CurrentSignature] = None  # the stator current's sidebands over the window; None without it
    tooth: Optional[Departure] = None  # the tooth trend's strongest departure; None without a trend or a verdict
    change: Optional[ToothChange] = None  # the window's most likely tooth change; None without a usable speed
    distance_threshold: float = float("nan")  # the healthy distance over which the features call a window faulty


def report_fields(event: MonitorEvent) -> dict:
    """A window's verdict and features under FaultReport's field names: the live node's message and the
    replay's JSON line are both made of this."""
    features, verdict = event.report
    orders = sorted(features.sideband_levels_db)
    return {
        "window_first_sample_index": event.window_start, "window_sample_count": event.window_samples,
        "verdict": verdict.verdict.value, "fault_type": verdict.fault_type, "stage": verdict.stage,
        "confidence": verdict.confidence, "shaft_frequency": features.shaft_frequency,
        "mesh_frequency": features.mesh_frequency, "sideband_orders": orders,
        "sideband_levels_db": [features.sideband_levels_db[k] for k in orders],
        "sideband_extent": features.sideband_extent, "rms": features.rms, "kurtosis": features.kurtosis,
        "crest_factor": features.crest_factor, "fm4": features.fm4, "na4": features.na4,
        "phase_area_ratio": features.phase_area_ratio, "summary": verdict.summary,
        "healthy_distance": verdict.healthy_distance, "healthy_distance_threshold": event.distance_threshold,
        "tooth_departure": event.tooth.departure if event.tooth else float("nan"),
        "tooth_departure_threshold": event.tooth.threshold if event.tooth else float("nan"),
        **change_fields(event.change, verdict), **current_fields(event.current),
    }


def change_fields(change: ToothChange | None, verdict: Verdict) -> dict:
    """The window's tooth change under FaultReport's field names."""
    found = change is not None and change.found
    return {"change_score": change.statistic if change is not None else float("nan"),
            "change_threshold": CHANGE_THRESHOLD, "change_fraction": change.fraction if found else float("nan"),
            "consistent_fraction": consistent_share(change, verdict)}


def consistent_share(change: ToothChange | None, verdict: Verdict) -> float:
    """The share of the window in the state ``verdict`` names: the whole window where no change is found, or
    where the verdict names no state (no_data)."""
    if change is None or verdict.verdict is VerdictKind.NO_DATA:
        return 1.0
    return change.consistent_fraction(verdict.verdict is not VerdictKind.HEALTHY)


def straddling(verdict: Verdict, change: ToothChange | None, window: float) -> Verdict:
    """The verdict of a window a tooth changed in, its confidence scaled by the share of the window in the state
    it names: the window holds two states, and its features mix them."""
    if change is None or not change.found:
        return verdict
    consistent = consistent_share(change, verdict)
    return dataclasses.replace(verdict, confidence=verdict.confidence * consistent,
                               summary=f"{verdict.summary}; a tooth changes {change.fraction * window:.2f} s into "
                                       f"the window (contrast {change.statistic:.1f} >= {CHANGE_THRESHOLD:g}): "
                                       f"{consistent:.0%} of it is in the state named")


def current_fields(signature: CurrentSignature | None) -> dict:
    """The current's evidence under FaultReport's field names (no numbers without a current stream)."""
    if signature is None:
        return {"supply_frequency": float("nan"), "current_sideband_orders": [], "current_sideband_levels_db": [],
                "current_floor_db": float("nan")}
    orders = sorted(signature.sideband_levels_db)
    return {"supply_frequency": signature.supply_frequency, "current_sideband_orders": orders,
            "current_sideband_levels_db": [float(signature.sideband_levels_db[k]) for k in orders],
            "current_floor_db": signature.floor_db}


def typed_where_calibrated(verdict: Verdict, calibrated_teeth: tuple[int, int] | None,
                           settings: AnalysisSettings) -> Verdict:
    """The classifier's verdict, with the type its features name kept only on a pair of the tooth counts its faults
    were simulated on. On other kinematics a fault moves the features elsewhere: small_50hz_realistic's stages 2-4
    were typed right in 10 % of their windows and wrong in 15 %, and another authors' cracked tooth
    (docs/outside_evaluation.md) was named a flank fracture in every window. There a fault the features type is a
    fault of undetermined type; a tooth signature may still name it (``tooth_verdict``)."""
    teeth = (settings.pinion_teeth, settings.wheel_teeth)
    if verdict.verdict is not VerdictKind.FAULT or calibrated_teeth is None or teeth == calibrated_teeth:
        return verdict
    return Verdict(VerdictKind.UNDETERMINED, "", 0, verdict.confidence, verdict.healthy_distance,
                   f"fault; type undetermined: the features' fault types are calibrated on a {calibrated_teeth[0]}/"
                   f"{calibrated_teeth[1]}-tooth pair, this one is {teeth[0]}/{teeth[1]} (the features: "
                   f"{verdict.summary})")


def typed_at_running_speed(verdict: Verdict, acceleration: float) -> Verdict:
    """``verdict`` with its fault type withheld in a window that shares samples with one whose shaft speed changes
    faster than RUNNING_ACCELERATION (``acceleration``: the larger of the two, relative per second): there it is a
    fault of undetermined type."""
    if verdict.verdict is not VerdictKind.FAULT or abs(acceleration) <= RUNNING_ACCELERATION:
        return verdict
    return Verdict(VerdictKind.UNDETERMINED, "", 0, verdict.confidence, verdict.healthy_distance,
                   f"fault; type undetermined: the shaft speed changes by {100 * abs(acceleration):.0f} % per second, "
                   f"faster than the fault types were calibrated at ({100 * RUNNING_ACCELERATION:.0f} %) (the "
                   f"features: {verdict.summary})")


def tooth_verdict(verdict: Verdict, found: Departure, signatures: ToothSignatures | None,
                  pinion_teeth: int) -> Verdict:
    """The classifier's verdict with the tooth trend's evidence. A tooth that departs from the machine's healthy
    average is named by its departure's shape where that is as alike a calibrated fault's as the calibration's
    machines are to each other (``ToothSignatures``): on a machine whose own errors outweigh a crack in the
    features, the shape tells the fault where they cannot. Otherwise a window whose features lie within the
    machine's healthy range while a tooth departs is a fault whose type the features do not tell."""
    if not found.departs:
        return verdict
    evidence = (f"a tooth departs from this machine's healthy average ({found.departure:.1f} > "
                f"{found.threshold:.1f} over the last {found.windows} windows, in {found.weighting})")
    shape = "" if found.shape_windows in (None, found.windows) else \
        f", its shape from the {found.shape_windows} of them at this speed"
    if signatures is not None:
        match = signatures.match(signature(found.deviation, pinion_teeth))
        if match.similarity >= signatures.threshold:
            label = match.label
            return Verdict(VerdictKind.FAULT, label.fault_type, label.stage, match.similarity,
                           verdict.healthy_distance,
                           f"{label.fault_type} stage {label.stage} by its tooth's departure, {match.similarity:.2f} "
                           f"alike the calibration's {label} (the most alike {match.other_type} "
                           f"{match.other_similarity:.2f}{shape}); {evidence}; the features: {verdict.summary}")
    if verdict.verdict is not VerdictKind.HEALTHY:
        return verdict
    return Verdict(VerdictKind.UNDETERMINED, "", 0, float(min(1.0, 1.0 - found.threshold / (2 * found.departure))),
                   verdict.healthy_distance,
                   f"fault; type undetermined: {evidence} while the features lie within its healthy range (distance "
                   f"{verdict.healthy_distance:.1f})")


PHASE_POINTS = 2000  # at most, of a window's phase portrait in its view


def view_fields(event: MonitorEvent, settings: AnalysisSettings) -> dict:
    """An analysed window's spectrum around f_m with its sideband lines, TSA and phase portrait, under
    WindowView's field names (the live node's message is made of this)."""
    features = event.report[0]
    spectrum, tsa = event.signals["spectrum"], event.signals["tsa"]
    fm, fr, orders = features.mesh_frequency, features.shaft_frequency, settings.sideband_orders
    near = np.abs(spectrum.frequencies - fm) <= (orders + 2) * fr
    ks = list(range(-orders, orders + 1))
    every = max(1, event.signals["displacement"].shape[0] // PHASE_POINTS)
    return {
        "window_first_sample_index": event.window_start, "shaft_frequency": fr, "mesh_frequency": fm,
        "spectrum_frequency": spectrum.frequencies[near].tolist(),
        "spectrum_amplitude": spectrum.amplitudes[near].tolist(),
        "sideband_order": ks, "sideband_frequency": [fm + k * fr for k in ks],
        "sideband_amplitude": [spectrum.line(fm + k * fr) for k in ks],
        "tsa_angle": (2 * np.pi * np.arange(tsa.shape[0]) / tsa.shape[0]).tolist(), "tsa": tsa.tolist(),
        "phase_displacement": event.signals["displacement"][::every].tolist(),
        "phase_velocity": event.signals["velocity"][::every].tolist(),
    }


class WindowMonitor:
    def __init__(self, window: float, overlap: float, channel: str, settings: AnalysisSettings,
                 classifier: FaultClassifier | None, baseline: Baseline | None = None, baseline_windows: int = 3):
        self.window, self.overlap, self.channel = window, overlap, channel
        self.settings, self.classifier = settings, classifier
        self.baseline, self.baseline_windows = baseline, baseline_windows
        self.machine: FeatureBaseline | None = None  # the machine's own healthy features; None: the calibration's
        self.tooth_trend: ToothTrend | None = None  # the departure from the machine's own pinion average
        self.speed_lag = 0.0  # [s] of the vibration behind the speed stream, the machine's own (stream_lag)
        self.type_vote = TypeVote()  # the fault type and stage the last judged windows agree on
        self._learning: list[tuple[np.ndarray, float | None]] = []
        self._declared = 0  # windows still to learn the machine's baseline from (0: not learning)
        self._healthy: list[DeclaredWindow] = []
        self._last_fr: float | None = None
        self._fitted_fr: float | None = None  # [Hz] the speed stream's at the last window it fitted; None: none yet
        self._run: int | None = None
        self._reset(None)

    def declare_healthy(self, windows: int) -> None:
        """The machine is healthy now: its baseline is learned (again) from the next ``windows`` steady windows,
        which get no verdict meanwhile."""
        if windows < 1:
            raise ValueError(f"a baseline is learned from at least one window, got {windows}")
        self._declared, self._healthy = windows, []

    def use_baseline(self, baseline: MachineBaseline) -> None:
        """Judge against ``baseline`` from the next window on (a saved one, or one just learned); ValueError if its
        pinion average was taken at another number of points a turn."""
        if baseline.tooth is not None and len(baseline.tooth.template) != self.settings.tsa_points:
            raise ValueError(f"the baseline's pinion average has {len(baseline.tooth.template)} points a turn, this "
                             f"machine's analysis takes {self.settings.tsa_points}: it belongs to another machine")
        self.baseline, self.machine = baseline.phase, baseline.features
        self.tooth_trend = ToothTrend(baseline.tooth, self.settings.pinion_teeth) if baseline.tooth else None
        self.speed_lag = baseline.speed_lag
        self.type_vote.clear()  # the types named so far were judged against another baseline

    @property
    def machine_baseline(self) -> MachineBaseline | None:
        """The baseline in use: the phase-portrait reference, and this machine's features once it has any."""
        if self.baseline is None:
            return None
        return MachineBaseline(self.baseline, self.machine, self.tooth_trend.baseline if self.tooth_trend else None,
                               self.speed_lag)

    @property
    def comb_thresholds(self) -> tuple[float, float]:
        """The halfway and the odd contrast [dB] the speed stream's fit is held to: the machine's own where its
        baseline has them, COMB_OVER_HALFWAY_DB and ODD_COMB_DB otherwise."""
        halfway, odd = (self.machine.comb_over_halfway_db, self.machine.odd_comb_db) if self.machine is not None \
            else (None, None)
        return (COMB_OVER_HALFWAY_DB if halfway is None else halfway, ODD_COMB_DB if odd is None else odd)

    def _held_comb(self, fr: float) -> tuple[float, float]:
        """The halfway and the odd contrast [dB] a window's speed-stream fit at ``fr`` [Hz] is held to: none while a
        healthy period is declared (the operator vouches for the stream) or while the stream goes on without a jump
        from a window it fitted (STREAM_JUMP); otherwise ``comb_thresholds``."""
        following = self._fitted_fr is not None and abs(fr - self._fitted_fr) <= STREAM_JUMP * self._fitted_fr
        return (-math.inf, -math.inf) if self._declared or following else self.comb_thresholds

    def _acceleration(self, start: int, n: int, shaft_frequency: float) -> float:
        """The shaft speed's relative change per second from the last window to this one, or the last window's
        where this one shares samples with it and it changed faster (0 without a last window)."""
        last, self._last_speed = self._last_speed, None
        if not (shaft_frequency > 0 and np.isfinite(shaft_frequency)):
            return 0.0
        acceleration = 0.0
        if last is not None and last[0] < start:
            acceleration = (shaft_frequency - last[2]) / shaft_frequency / ((start - last[0]) / self.rate)
        self._last_speed = (start, start + n, shaft_frequency, acceleration)
        if last is not None and start < last[1] and abs(last[3]) > abs(acceleration):
            return last[3]
        return acceleration

    @property
    def learning(self) -> tuple[int, int] | None:
        """(windows learned, windows declared) while the machine's baseline is being learned, else None."""
        return (len(self._healthy), len(self._healthy) + self._declared) if self._declared else None

    def _reset(self, rate: float | None) -> None:
        self.rate = rate
        self._fitted_fr = None
        self._restart_windows()
        self._buffer_start = 0  # stream index of _buffer[0]
        self._next_index = None

    def _restart_windows(self) -> None:
        """Drop the samples gathered so far; the tooth trend, which averages consecutive windows, starts again, and so
        do the speed's change from window to window and the vote on the type."""
        self._buffer = np.empty(0)
        self._last_speed = None  # (first sample, end sample, shaft frequency [Hz], change per second)
        self.type_vote.clear()
        if self.tooth_trend is not None:
            self.tooth_trend.clear()

    def add(self, block, speed: SpeedHistory, current: StreamHistory | None = None) -> list[MonitorEvent]:
        """Feed one validated Waveform, with the speed stream so far and a phase current's (None: no current
        stream); returns what happened (problems and reports)."""
        events = []
        if self.channel not in block.channel_names:
            return [MonitorEvent(problem=f"block has no channel {self.channel!r} (it has "
                                         f"{', '.join(block.channel_names)})")]
        n = int(round(self.window * block.sample_rate))
        if not MIN_WINDOW_SAMPLES <= n <= MAX_WINDOW_SAMPLES:
            return [MonitorEvent(problem=f"a {block.sample_rate:g} Hz stream gives {n} samples per {self.window:g} s "
                                         f"window (the analysis takes {MIN_WINDOW_SAMPLES} to {MAX_WINDOW_SAMPLES}): "
                                         "block ignored")]
        if block.run_id != self._run:
            if self._run is not None:
                events.append(MonitorEvent(problem=f"the drivetrain started run {block.run_id} (after run "
                                                   f"{self._run}): the analysis restarts at its sample "
                                                   f"{block.first_sample_index}"))
            self._run = block.run_id
            self._reset(None)
        if self.rate is not None and block.sample_rate != self.rate:
            events.append(MonitorEvent(problem=f"sample rate changed from {self.rate:g} to {block.sample_rate:g} "
                                               "Hz: analysis restarts"))
            self._reset(block.sample_rate)
        if self.rate is None:
            self._reset(block.sample_rate)
        if self._next_index is not None and block.first_sample_index != self._next_index:
            lost = block.first_sample_index - self._next_index
            what = f"gap of {lost} samples" if lost > 0 else f"stream went back by {-lost} samples"
            events.append(MonitorEvent(problem=f"{what} before sample {block.first_sample_index}: the "
                                               "window restarts"))
            self._restart_windows()
        if self._buffer.size == 0:
            self._buffer_start = block.first_sample_index
        self._next_index = block.next_sample_index
        column = block.samples[:, block.channel_names.index(self.channel)]
        self._buffer = np.concatenate([self._buffer, column])
        return events + self._windows(speed, current, column.shape[0])

    def flush(self, speed: SpeedHistory, current: StreamHistory | None = None) -> list[MonitorEvent]:
        """The windows the stream has completed that still wait for the speed or current stream to reach their
        end (at the end of a recording)."""
        return self._windows(speed, current, 0) if self.rate is not None else []

    def _windows(self, speed: SpeedHistory, current: StreamHistory | None, newest: int) -> list[MonitorEvent]:
        """Analyse every window the buffer completes. A window that the newest block (``newest`` samples)
        completes waits one block for the speed and current streams to reach its end: the motor publishes a
        block's speed and current after its torque, so they may arrive after the accelerometer block they cover."""
        events = []
        n = int(round(self.window * self.rate))
        step = max(1, int(round(n * (1.0 - self.overlap))))
        while self._buffer.size >= n:
            start = self._buffer_start
            t0 = start / self.rate
            t1 = t0 + self.window
            if self._buffer.size - n < newest and (speed.lags(t1) or (current is not None and current.lags(t1))):
                break
            samples = self._buffer[:n]
            fr = speed.shaft_frequency(t0, t1)
            event = self._analyse(samples, start, n, fr,
                                  lambda: speed.angle_grid(t0, t1, n, self.rate, self.speed_lag),
                                  lambda: RawWindow(samples.copy(), t0, *speed.samples(t0 - MAX_LAG, t1 + MAX_LAG)))
            covered = current.window(t0, t1) if current is not None else None
            if covered is not None and event.report[0].shaft_frequency > 0:
                event.current = current_signature(*covered, event.report[0].shaft_frequency)
            events.append(event)
            self._buffer = self._buffer[step:]
            self._buffer_start += step
        return events

    def _pinion_turns(self, signals: dict) -> np.ndarray:
        return pinion_turns(signals["angle"], self.settings.tsa_points, self.settings.pinion_teeth,
                            self.settings.wheel_teeth)

    def _learn_declared(self) -> MachineBaseline:
        """The baseline of the declared windows, each taken in orders again at the machine's own lag of the
        vibration behind the speed stream (``stream_lag``), where it is learnt to be other than the one in use."""
        lag = learn_lag([h.raw for h in self._healthy], self.rate, self.settings)
        healthy = self._healthy if lag == self.speed_lag else [self._at_lag(h, lag) for h in self._healthy]
        fits = [h.fit for h in healthy if h.fit is not None]
        return learn_machine_baseline(
            [h.analysed for h in healthy], [h.features for h in healthy], self.rate,
            [h.shaft_frequency for h in healthy], self.settings, self.classifier, [h.average for h in healthy],
            declared_contrast([f.over_halfway_db for f in fits], COMB_OVER_HALFWAY_DB),
            declared_contrast([f.odd_db for f in fits], ODD_COMB_DB), lag)

    def _at_lag(self, declared: DeclaredWindow, lag: float) -> DeclaredWindow:
        """The declared window taken in orders with its vibration ``lag`` [s] behind the speed stream; as it was
        where the speed stream cannot take it so."""
        raw = declared.raw
        tracked = self._order_tracked(raw.samples, lambda: angle_grid(raw.samples.shape[0], self.rate, raw.start,
                                                                       raw.speed_times, raw.speeds, lag))
        if tracked is None:
            return declared
        features, signals, (analysed, fr) = tracked
        return DeclaredWindow(analysed, fr, features, self._pinion_turns(signals).mean(axis=0), declared.fit, raw)

    def _order_tracked(self, samples: np.ndarray, grid) -> tuple | None:
        """The window's features, signals and (resampled samples, mean shaft frequency) in orders (resampled at
        equal shaft angles, at the ``AngleGrid`` ``grid()`` gives), or None where the speed stream cannot give
        them."""
        try:
            tracked = grid()
            resampled, fr = tracked.resample(samples), tracked.mean_frequency
            features, signals = analyse_window(resampled, self.rate, fr, self.settings, self.baseline)
        except (ValueError, Unanalysable):
            return None
        return dataclasses.replace(features, shaft_frequency_source=ORDER_TRACKED), signals, (resampled, fr)

    def _analyse(self, samples: np.ndarray, start: int, n: int, fr: float | None, grid, raw) -> MonitorEvent:
        # Where the speed stream covers the window, the window is taken in orders: its speed may change (a ramp, a
        # fluctuating load) without smearing the lines. Elsewhere it is judged only at a steady speed, told by
        # the signal's own estimate holding from the last window.
        tracked = self._order_tracked(samples, grid) if fr is not None else None
        if tracked is not None:
            features, signals, analysed = tracked
            self._last_fr, why = features.shaft_frequency, ""
        else:
            try:
                features, signals = analyse_window(samples, self.rate, fr, self.settings, self.baseline)
            except Unanalysable as refusal:
                self._last_fr = None
                verdict = None if self.classifier is None else Verdict(VerdictKind.NO_DATA, "", 0, 0.0,
                                                                       float("nan"), f"no verdict: {refusal}")
                return MonitorEvent(report=(refusal.features, verdict), window_start=start, window_samples=n,
                                    unjudged=str(refusal))
            previous, self._last_fr = self._last_fr, features.shaft_frequency
            steady = previous is not None and abs(features.shaft_frequency - previous) < STEADY * previous
            why = "" if steady else "the speed is changing"
            analysed = (samples, fr)
        fit = None  # the speed stream's fit to the window, where it was read
        if not why and features.shaft_frequency_source in ("speed", ORDER_TRACKED):
            fit = speed_fit(signals["spectrum"], features.shaft_frequency, self.settings.pinion_teeth,
                            self.settings.sideband_orders)
            why = speed_misfit(fit, features.shaft_frequency, *self._held_comb(features.shaft_frequency))
            self._fitted_fr = None if why else features.shaft_frequency
        elif fr is None:
            self._fitted_fr = None  # a stream that comes back may come back wrong
        learned = None
        change = average = None
        if not why:  # a usable speed: the pinion's turns, and whether a tooth changed in them, whatever the verdict
            turns = self._pinion_turns(signals)
            average, change = turns.mean(axis=0), tooth_change(turns, self.settings.pinion_teeth)
        if self._declared and not why:
            self._healthy.append(DeclaredWindow(analysed[0].copy(), analysed[1], features, average, fit, raw()))
            self._declared -= 1
            total = len(self._healthy) + self._declared
            why = f"learning this machine's healthy baseline: window {len(self._healthy)} of {total}"
            if not self._declared:
                learned = self._learn_declared()
                self.use_baseline(learned)
                self._healthy = []
        if not why and self.classifier is not None:
            low, high = self.machine.speed_range() if self.machine is not None else \
                self.classifier.shaft_frequency_range
            if not low <= features.shaft_frequency <= high:
                covered = "its baseline's" if self.machine is not None else "the calibrated"
                why = f"shaft frequency {features.shaft_frequency:.1f} Hz outside {covered} {low:.1f}-{high:.1f} Hz"
        tooth = None
        if self.classifier is None:
            verdict = None
        elif why:
            verdict = Verdict(VerdictKind.NO_DATA, "", 0, 0.0, float("nan"), f"no verdict: {why}")
        else:
            verdict = typed_where_calibrated(self.classifier.classify(features, self.machine),
                                             self.classifier.calibrated_teeth, self.settings)
        if self.tooth_trend is not None and verdict is not None:
            if why:
                self.tooth_trend.clear()  # the trend averages consecutive judged windows
            else:
                tooth = self.tooth_trend.add(average, features.shaft_frequency)
                verdict = tooth_verdict(verdict, tooth, self.classifier.tooth_signatures, self.settings.pinion_teeth)
        acceleration = self._acceleration(start, n, features.shaft_frequency)
        if why or (change is not None and change.found):
            self.type_vote.clear()  # the windows before this one may hold another state of the machine
        if verdict is not None and not why:
            verdict = straddling(self.type_vote.voted(typed_at_running_speed(verdict, acceleration)), change,
                                 self.window)
        looks_healthy = verdict is None or verdict.verdict is VerdictKind.HEALTHY
        if self.baseline is None and not why and looks_healthy and len(self._learning) < self.baseline_windows:
            # the phase-portrait and NA4 baseline: the first steady windows that look healthy
            self._learning.append((analysed[0].copy(), analysed[1]))
            if len(self._learning) == self.baseline_windows:
                self.baseline = learn_baseline([s for s, _ in self._learning], self.rate,
                                               [f for _, f in self._learning], self.settings)
        return MonitorEvent(report=(features, verdict), window_start=start, window_samples=n, unjudged=why,
                            signals=signals, learned=learned, tooth=tooth, change=change,
                            distance_threshold=float("nan") if verdict is None or why else self.classifier.threshold)
