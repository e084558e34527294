"""The evaluations' detection score (drivetrain_lab.machine_evaluation), ROC curves and operating points
(drivetrain_lab.roc)."""
from pathlib import Path

import numpy as np
import pytest

from drivetrain_lab.machine_evaluation import ALARMS, detection_score, window_outcomes
from drivetrain_lab.roc import area, best_detection, rate_above, roc
from fault_detector_node.replay import replay

BAGS = Path(__file__).resolve().parents[1] / "bags"


def test_the_roc_curve_runs_from_no_alarm_to_all_and_takes_tied_scores_together():
    fpr, tpr = roc([0.1, 0.5, 0.5, 2.0], [0.5, 3.0, 4.0])
    assert list(fpr) == [0.0, 0.0, 0.0, 0.25, 0.75, 1.0]
    assert list(tpr) == pytest.approx([0.0, 1 / 3, 2 / 3, 2 / 3, 1.0, 1.0])
    assert area(fpr, tpr) == pytest.approx(0.25 * 2 / 3 + 0.5 * (2 / 3 + 1) / 2 + 0.25)
    assert area(*roc([0.0, 0.1], [1.0, 2.0])) == 1.0 and area(*roc([1.0, 2.0], [0.0, 0.1])) == 0.0


def test_another_operating_point_keeps_the_false_alarms_within_the_rate_asked():
    negatives = list(np.linspace(0.0, 0.99, 100))  # 100 healthy windows
    positives = [0.5, 0.97, 0.985, 1.5]
    rate, threshold = best_detection(negatives, positives, 0.02)  # two false alarms allowed
    assert threshold == pytest.approx(0.97) and rate_above(negatives, threshold) == 0.02
    assert rate == 0.5  # 0.985 and 1.5
    assert best_detection(negatives, positives, 0.0) == (0.25, pytest.approx(0.99))


def test_the_score_is_the_larger_ratio_and_nan_parts_are_left_out():
    report = {"healthy_distance": 3.0, "healthy_distance_threshold": 6.0, "tooth_departure": 9.0,
              "tooth_departure_threshold": 4.5}
    assert detection_score(report) == 2.0
    assert detection_score(dict(report, tooth_departure=float("nan"))) == 0.5
    assert np.isnan(detection_score(dict(report, tooth_departure=float("nan"), healthy_distance=float("nan"))))


@pytest.mark.parametrize("bag", ["healthy", "root_fracture_4", "paper_realistic_healthy"])
def test_a_window_alarms_exactly_where_its_detection_score_exceeds_1(bag):
    reports = replay(str(BAGS / bag)).reports
    outcomes = window_outcomes(reports)
    assert outcomes and all((score > 1.0) == alarmed for score, _, alarmed in outcomes)
    assert [alarmed for _, _, alarmed in outcomes] == [r["verdict"] in ALARMS for r in reports
                                                       if r["verdict"] != "no_data"]
