"""Fault classifier on window features: detection, then type and stage, or "type undetermined".

Two steps, both fitted by ``fit`` on labelled feature vectors that the calibration generates with the simulator
(``drivetrain_lab.calibration``):
1. Detection: the Mahalanobis distance of a window's features from the healthy class (its own mean and
   covariance). A window is faulty when the distance exceeds the threshold, set at the healthy calibration
   windows' 99.9th percentile times a margin.
2. Diagnosis: linear discriminant analysis (one pooled covariance) over the fault classes; the type is the
   one with the largest summed posterior. If that sum is below ``type_confidence`` the answer is "fault, type
   undetermined": early stages look alike (the paper says so too) and a guess would not help anyone. The
   stage is the type's most probable one; if it holds less than ``stage_confidence`` of the type's posterior
   the answer is the type with stage 0, "stage undetermined" (TFF 3 and TFF 4 differ only near the tip). The
   discriminant's posteriors between those two are overconfident: at 0.8 it named TFF 4 windows of the paper's
   rated point stage 3 with 0.81; the calibration asks for 0.9.

All features are baseline-free, so a bag that starts faulty is diagnosed as well as a live run. Given a machine's
own healthy baseline (``baseline.py``), detection is relative to it instead.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .analysis import WindowFeatures
from .labels import FaultLabel, VerdictKind
from .tooth_trend import ToothSignatures

FEATURE_NAMES = ("mean_sideband_db", "max_sideband_db", "sideband_extent", "log_kurtosis", "log_crest_factor",
                 "log_fm4", "mesh_to_second_mesh_db", "second_mesh_sideband_db", "entry_transient_deficit")

# Detection uses the spectral and statistical features only. The entry-transient deficit locates the faulty
# tooth by its impact, so it means something only once there is one: it serves the diagnosis.
DETECTION_FEATURES = 8

DEFAULT_MODEL = Path(__file__).resolve().parent / "model" / "detector_model.json"


def feature_vector(f: WindowFeatures) -> np.ndarray:
    second = np.mean([v for k, v in f.second_sideband_levels_db.items() if abs(k) <= 3]) \
        if f.second_sideband_levels_db else 0.0
    return np.array([f.mean_sideband_db, f.max_sideband_db, f.sideband_extent, np.log10(f.kurtosis),
                     np.log10(f.crest_factor), np.log10(f.fm4),
                     20 * np.log10(f.mesh_level / f.second_mesh_level), second,
                     f.entry_transient_deficit])


class ModelError(ValueError):
    """A classifier model file that cannot be used; the text says why."""


@dataclass(frozen=True)
class Verdict:
    verdict: VerdictKind
    fault_type: str  # "" unless verdict is FAULT
    stage: int  # 0 unless verdict is FAULT; 0 with a fault type: stage undetermined
    confidence: float  # [0, 1]
    healthy_distance: float  # Mahalanobis distance from the healthy class
    summary: str


class FaultClassifier:
    def __init__(self, model: dict):
        if list(model["feature_names"]) != list(FEATURE_NAMES):
            raise ModelError(f"the model was fitted on the features {model['feature_names']}, this detector "
                             f"computes {list(FEATURE_NAMES)}: calibrate it again")
        self.classes = [FaultLabel.parse(name) for name in model["classes"]]
        self.means = np.array(model["means"])
        self.scale = np.array(model["scale"])
        self.offset = np.array(model["offset"])
        self.pooled_inverse = np.linalg.inv(np.array(model["pooled_covariance"]))
        self.healthy_mean = np.array(model["healthy_mean"])
        self.healthy_inverse = np.linalg.inv(np.array(model["healthy_covariance"]))
        self.threshold = float(model["healthy_threshold"])
        self.type_confidence = float(model["type_confidence"])
        self.stage_confidence = float(model["stage_confidence"])
        self.log_priors = np.log(np.array(model["priors"]))
        # shaft frequencies the calibration covered, with a 10 % margin
        self.shaft_frequency_range = tuple(model.get("shaft_frequency_range_hz", (0.0, float("inf"))))
        # (pinion, wheel) teeth of the pair the calibration's faults were simulated on; None: a model that does not
        # say (one fitted in a test), whose types are taken on any pair
        teeth = model.get("calibrated_teeth")
        self.calibrated_teeth = None if teeth is None else (int(teeth[0]), int(teeth[1]))
        # the shapes that name a tooth's departure from a machine's own healthy average (tooth_calibration)
        signatures = model.get("tooth_signatures")
        self.tooth_signatures = ToothSignatures.from_dict(signatures) if signatures is not None else None

    @classmethod
    def load(cls, path: str | Path = DEFAULT_MODEL) -> "FaultClassifier":
        """The model stored at ``path``; ModelError says in one line why it cannot be used."""
        try:
            with open(path) as handle:
                return cls(json.load(handle))
        except OSError as error:
            raise ModelError(f"cannot read the classifier model {path}: {error.strerror}") from None
        except json.JSONDecodeError as error:
            raise ModelError(f"the classifier model {path} is not JSON: {error}") from None
        except (KeyError, TypeError, ValueError, np.linalg.LinAlgError) as error:
            if isinstance(error, ModelError):
                raise ModelError(f"{path}: {error}") from None
            raise ModelError(f"the classifier model {path} is incomplete or malformed ({type(error).__name__}: "
                             f"{error})") from None

    def standardise(self, x: np.ndarray) -> np.ndarray:
        """A feature vector in the model's standardised units."""
        return (x - self.offset) / self.scale

    def healthy_distance(self, x: np.ndarray, machine=None) -> float:
        """Mahalanobis distance of feature vector ``x`` from the healthy class: the calibration's, or a machine's
        own (a ``baseline.FeatureBaseline``)."""
        centre, inverse = self._healthy(machine)
        d = self.standardise(x)[:DETECTION_FEATURES] - centre
        return float(np.sqrt(d @ inverse @ d))

    def _healthy(self, machine) -> tuple[np.ndarray, np.ndarray]:
        if machine is None:
            return self.healthy_mean, self.healthy_inverse
        return np.array(machine.mean[:DETECTION_FEATURES]), np.linalg.inv(np.array(machine.covariance))

    def classify(self, features: WindowFeatures, machine=None) -> Verdict:
        """The verdict on one window; ``machine`` (a ``baseline.FeatureBaseline``): judged against that machine's
        declared healthy windows, the diagnosis on the features less its offset from the calibration's healthy."""
        x = feature_vector(features)
        distance = self.healthy_distance(x, machine)
        if distance <= self.threshold:
            return Verdict(VerdictKind.HEALTHY, "", 0, float(min(1.0, 1.0 - distance / (2 * self.threshold))), distance,
                           f"features within the healthy range (distance {distance:.1f} <= {self.threshold:.1f})")
        z = self.standardise(x)
        if machine is not None:
            z[:DETECTION_FEATURES] -= np.array(machine.mean[:DETECTION_FEATURES]) - self.healthy_mean
        scores = np.array([-0.5 * (z - m) @ self.pooled_inverse @ (z - m) for m in self.means]) + self.log_priors
        posterior = np.exp(scores - scores.max())
        posterior /= posterior.sum()
        by_type: dict[str, float] = {}
        for label, p in zip(self.classes, posterior):
            by_type[label.fault_type] = by_type.get(label.fault_type, 0.0) + p
        kind, p_type = max(by_type.items(), key=lambda item: item[1])
        detail = (f"distance {distance:.1f} from healthy; sidebands to +-{features.sideband_extent} f_r, "
                  f"max {features.max_sideband_db:.1f} dB re mesh, FM4 {features.fm4:.1f}, "
                  f"entry-transient deficit {features.entry_transient_deficit:.2f}")
        if p_type < self.type_confidence:
            ranked = sorted(by_type.items(), key=lambda item: -item[1])[:2]
            return Verdict(VerdictKind.UNDETERMINED, "", 0, float(p_type), distance,
                           f"fault; type undetermined ({ranked[0][0]} {ranked[0][1]:.2f}, "
                           f"{ranked[1][0]} {ranked[1][1]:.2f}); {detail}")
        stages = sorted(((label.stage, p / p_type) for label, p in zip(self.classes, posterior)
                         if label.fault_type == kind), key=lambda item: -item[1])
        stage, p_stage = stages[0]
        if p_stage < self.stage_confidence:
            likely = ", ".join(f"stage {s}: {p:.2f}" for s, p in stages[:2])
            return Verdict(VerdictKind.FAULT, kind, 0, float(p_type), distance,
                           f"{kind}, stage undetermined ({likely}); {detail}")
        return Verdict(VerdictKind.FAULT, kind, stage, float(p_type), distance, f"{kind} stage {stage}; {detail}")


def fit(vectors: np.ndarray, labels: list[FaultLabel], type_confidence: float = 0.8, stage_confidence: float = 0.9,
        margin: float = 1.2) -> dict:
    """The model from labelled feature vectors."""
    labels = np.array([str(label) for label in labels])
    offset = vectors.mean(axis=0)
    scale = vectors.std(axis=0) + 1e-9
    z = (vectors - offset) / scale
    healthy = z[labels == str(FaultLabel())][:, :DETECTION_FEATURES]
    healthy_mean = healthy.mean(axis=0)
    healthy_cov = np.cov(healthy, rowvar=False) + 1e-6 * np.eye(DETECTION_FEATURES)
    inverse = np.linalg.inv(healthy_cov)
    distances = np.sqrt(np.einsum("ij,jk,ik->i", healthy - healthy_mean, inverse, healthy - healthy_mean))
    classes = sorted(set(labels) - {str(FaultLabel())})
    means = np.array([z[labels == c].mean(axis=0) for c in classes])
    residuals = np.concatenate([z[labels == c] - m for c, m in zip(classes, means)])
    pooled = np.cov(residuals, rowvar=False) + 1e-6 * np.eye(z.shape[1])
    return {
        "feature_names": list(FEATURE_NAMES), "classes": classes, "means": means.tolist(),
        "offset": offset.tolist(), "scale": scale.tolist(), "pooled_covariance": pooled.tolist(),
        "healthy_mean": healthy_mean.tolist(), "healthy_covariance": healthy_cov.tolist(),
        "healthy_threshold": float(np.percentile(distances, 99.9) * margin),
        "type_confidence": type_confidence, "stage_confidence": stage_confidence,
        "priors": [1.0 / len(classes)] * len(classes),
    }
