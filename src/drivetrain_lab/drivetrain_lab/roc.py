"""ROC curves of a detection score and the operating points on them, as the evaluations report them."""
from __future__ import annotations

import math

import numpy as np


def roc(negatives, positives) -> tuple[np.ndarray, np.ndarray]:
    """(false-alarm rate, detection rate) of the rule "score > t" for every t from above the largest score down
    (ties taken together), from (0, 0) to (1, 1)."""
    scores = np.concatenate([np.asarray(negatives, dtype=float), np.asarray(positives, dtype=float)])
    truth = np.concatenate([np.zeros(len(negatives)), np.ones(len(positives))])
    order = np.argsort(-scores, kind="stable")
    scores, truth = scores[order], truth[order]
    last_of_tie = np.r_[np.flatnonzero(np.diff(scores)), scores.shape[0] - 1]
    tp, fp = np.cumsum(truth)[last_of_tie], np.cumsum(1 - truth)[last_of_tie]
    return np.r_[0.0, fp / max(len(negatives), 1)], np.r_[0.0, tp / max(len(positives), 1)]


def area(fpr: np.ndarray, tpr: np.ndarray) -> float:
    """The area under a ROC curve (trapezoids)."""
    return float(np.sum(np.diff(fpr) * 0.5 * (tpr[1:] + tpr[:-1])))


def rate_above(scores, threshold: float) -> float:
    """The share of ``scores`` over ``threshold`` (NaN for none)."""
    return float(np.mean(np.asarray(scores) > threshold)) if len(scores) else float("nan")


def best_detection(negatives, positives, false_alarms: float) -> tuple[float, float]:
    """(detection rate, threshold) of the lowest threshold whose false-alarm rate stays within ``false_alarms``:
    what another operating point of the same score would give."""
    threshold = float(np.max(negatives)) if len(negatives) else 0.0
    allowed = int(math.floor(false_alarms * len(negatives)))
    if allowed:
        threshold = float(np.sort(negatives)[-allowed - 1])
    return rate_above(positives, threshold), threshold


ROC_CLASSES = ("stage 1", "stages 2-4")  # the fault windows' classes of the evaluations' ROC curves


def stage_class(stage: int) -> str:
    """The ROC class of a fault window of ``stage`` (1 to 4)."""
    return ROC_CLASSES[0] if stage == 1 else ROC_CLASSES[1]


COLOURS = ("tab:orange", "tab:blue", "tab:green")


def roc_panel(ax, negatives, classes: dict, false_alarms: float, title: str, first: bool = False,
              operating_point: float = 1.0) -> None:
    """One axes of ROC curves: each class's scores (``classes``: name -> scores) against the ``negatives``, the
    operating point (score over ``operating_point``) marked, the false-alarm target a dotted line; the ``first``
    of a row carries the axis label and the legend."""
    for (name, positives), colour in zip(classes.items(), COLOURS):
        ax.plot(*roc(negatives, positives), color=colour, label=name)
        ax.plot(rate_above(negatives, operating_point), rate_above(positives, operating_point), "o", color=colour,
                markersize=6)
    ax.axvline(false_alarms, color="grey", lw=0.8, ls=":")
    ax.set(title=title, xlabel="false-alarm rate", xlim=(-0.02, 1), ylim=(0, 1.02))
    ax.title.set_fontsize(9)
    if first:
        ax.set_ylabel("detection rate")
        ax.legend(loc="lower right", fontsize=8, title=f"o: score {operating_point:g}", title_fontsize=8)
