"""A machine's own healthy baseline: what "healthy" means for the machine watched, learned when the operator
declares it healthy, saved, and loaded at the next start.

Three parts. The phase-portrait and NA4 reference (``analysis.Baseline``), which scales the phase portrait and the
residual's kurtosis. The distribution of the classifier's features over the declared windows, in the
calibration's standardised units (``FeatureBaseline``): detection then measures a window's distance from this
machine's healthy windows, not from the calibration simulator's healthy gear, and the diagnosis sees the features
shifted by the difference of the two healthy means. And the machine's healthy pinion average
(``tooth_trend.ToothBaseline``), from which a cracked tooth departs before the features move. A machine whose
healthy signature is cleaner or rougher than the calibration's is judged against itself. With them, how long the
machine's vibration lags its speed stream (``stream_lag``), at which every window is taken in orders.
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass

import numpy as np

from .analysis import AnalysisSettings, Baseline, WindowFeatures, learn_baseline
from .classifier import DETECTION_FEATURES, FEATURE_NAMES, FaultClassifier, feature_vector
from .stream_lag import MAX_LAG
from .tooth_trend import ToothBaseline, learn_tooth_baseline, learnable

# [calibration healthy windows' worth] of weight the calibration's healthy covariance keeps against the declared
# windows' own: a few tens of windows estimate an 8 x 8 covariance poorly, so the machine's scatter is shrunk
# toward the calibration's shape (the posterior mean of a covariance under an inverse-Wishart prior).
PRIOR_WINDOWS = DETECTION_FEATURES + 2
SPEED_MARGIN = 0.1  # a baseline holds for shaft speeds up to 10 % outside the range it was learned over


@dataclass(frozen=True)
class FeatureBaseline:
    """The classifier's features over a machine's declared healthy windows (standardised as the model does)."""

    feature_names: tuple[str, ...]
    mean: tuple[float, ...]  # every feature
    covariance: tuple[tuple[float, ...], ...]  # of the detection features
    shaft_frequency_range: tuple[float, float]  # [Hz] over the declared windows
    # [dB] the halfway and the odd contrast the speed stream's fit is held to on this machine
    # (monitor.declared_contrast); None: the detector's default
    comb_over_halfway_db: float | None = None
    odd_comb_db: float | None = None

    def speed_range(self) -> tuple[float, float]:
        low, high = self.shaft_frequency_range
        return low * (1 - SPEED_MARGIN), high * (1 + SPEED_MARGIN)


def positive_definite(matrix: np.ndarray) -> bool:
    """Whether ``matrix`` is finite, symmetric and positive definite (a covariance that can be inverted)."""
    if not (np.all(np.isfinite(matrix)) and np.allclose(matrix, matrix.T)):
        return False
    try:
        np.linalg.cholesky(matrix)
    except np.linalg.LinAlgError:
        return False
    return True


@dataclass(frozen=True)
class MachineBaseline:
    phase: Baseline
    features: FeatureBaseline | None = None  # None: a phase-portrait reference only (learned at start)
    tooth: ToothBaseline | None = None  # None: too few declared windows, or a baseline saved without one
    speed_lag: float = 0.0  # [s] of the vibration behind the speed stream (stream_lag)

    def to_dict(self) -> dict:
        data = asdict(self.phase)
        if self.features is not None:
            data["features"] = asdict(self.features)
        if self.tooth is not None:
            data["tooth"] = self.tooth.to_dict()
        if self.speed_lag:
            data["speed_lag"] = self.speed_lag
        return data

    @classmethod
    def from_dict(cls, data: dict) -> "MachineBaseline":
        """ValueError names what is missing or wrong."""
        phase = Baseline.from_dict(data)
        lag = data.get("speed_lag", 0.0)
        if isinstance(lag, bool) or not isinstance(lag, (int, float)) or not abs(lag) <= MAX_LAG:
            raise ValueError(f"the baseline's speed_lag {lag!r} is not a lag of at most {MAX_LAG:g} s either way")
        if "features" not in data:
            return cls(phase, speed_lag=float(lag))
        tooth = ToothBaseline.from_dict(data["tooth"]) if "tooth" in data else None
        f = data["features"]
        try:
            names = tuple(f["feature_names"])
            mean = tuple(float(v) for v in f["mean"])
            covariance = tuple(tuple(float(v) for v in row) for row in f["covariance"])
            low, high = (float(v) for v in f["shaft_frequency_range"])
            contrasts = {key: None if f.get(key) is None else float(f[key])
                         for key in ("comb_over_halfway_db", "odd_comb_db")}
        except (KeyError, TypeError, ValueError) as error:
            raise ValueError(f"the baseline's features are incomplete or malformed ({type(error).__name__}: "
                             f"{error})") from None
        if names != FEATURE_NAMES:
            raise ValueError(f"the baseline was learned on the features {list(names)}, this detector computes "
                             f"{list(FEATURE_NAMES)}: learn it again")
        if len(mean) != len(names) or np.shape(covariance) != (DETECTION_FEATURES, DETECTION_FEATURES):
            raise ValueError("the baseline's feature mean or covariance has the wrong size")
        if not (np.all(np.isfinite(mean)) and positive_definite(np.array(covariance))):
            # the detector inverts the covariance at every window: a singular one would stop it there
            raise ValueError("the baseline's feature mean is not finite or its covariance not symmetric positive "
                             "definite: learn it again")
        if not 0 < low <= high:
            raise ValueError(f"the baseline's shaft frequency range {low:g}-{high:g} Hz is not a range")
        for key, value in contrasts.items():
            if value is not None and not np.isfinite(value):
                raise ValueError(f"the baseline's {key} {value} is not a number")
        return cls(phase, FeatureBaseline(names, mean, covariance, (low, high), **contrasts), tooth, float(lag))

    @classmethod
    def load(cls, path: str) -> "MachineBaseline":
        """The baseline stored at ``path``; ValueError says in one line why it cannot be used."""
        try:
            with open(path) as handle:
                return cls.from_dict(json.load(handle))
        except OSError as error:
            raise ValueError(f"cannot read the baseline {path}: {error.strerror}") from None
        except json.JSONDecodeError as error:
            raise ValueError(f"the baseline {path} is not JSON: {error}") from None
        except ValueError as error:
            raise ValueError(f"{path}: {error}") from None

    def save(self, path: str) -> None:
        """Write the baseline to ``path`` (OSError if it cannot be written)."""
        with open(path, "w") as handle:
            json.dump(self.to_dict(), handle, indent=1)


def learn_machine_baseline(windows: list[np.ndarray], features: list[WindowFeatures], sample_rate: float,
                           shaft_frequencies: list[float | None], settings: AnalysisSettings,
                           classifier: FaultClassifier | None,
                           pinion_averages: list[np.ndarray] = (),
                           comb_over_halfway_db: float | None = None,
                           odd_comb_db: float | None = None, speed_lag: float = 0.0) -> MachineBaseline:
    """The baseline of windows declared healthy; the feature part needs the classifier (its standardisation), the
    tooth part the windows' pinion averages (``tooth_trend.pinion_average``), enough for a horizon
    (``tooth_trend.learnable``). ``comb_over_halfway_db``, ``odd_comb_db``: the machine's own contrasts for the
    speed stream's fit (``monitor.declared_contrast``), kept with the features; ``speed_lag`` [s]: the lag the
    windows were taken in orders at (``stream_lag.learn_lag``)."""
    phase = learn_baseline(windows, sample_rate, shaft_frequencies, settings)
    if classifier is None:
        return MachineBaseline(phase, speed_lag=speed_lag)
    speeds = [f.shaft_frequency for f in features]
    tooth = learn_tooth_baseline(list(pinion_averages), settings.pinion_teeth, speeds) \
        if learnable(len(pinion_averages)) else None
    z = np.array([classifier.standardise(feature_vector(f)) for f in features])
    own = np.cov(z[:, :DETECTION_FEATURES], rowvar=False) if len(z) > 1 else np.zeros((DETECTION_FEATURES,) * 2)
    n = len(z)
    prior = np.linalg.inv(classifier.healthy_inverse)
    covariance = ((n - 1) * own + PRIOR_WINDOWS * prior) / (n - 1 + PRIOR_WINDOWS)
    return MachineBaseline(phase, FeatureBaseline(FEATURE_NAMES, tuple(z.mean(axis=0)),
                                                  tuple(map(tuple, covariance)), (min(speeds), max(speeds)),
                                                  comb_over_halfway_db, odd_comb_db), tooth, speed_lag)
