"""The tooth signatures' calibration: one template per fault and machine, the threshold from the machines judged
against each other."""
import numpy as np
import pytest

from drivetrain_lab.tooth_calibration import calibrate
from fault_detector_node.labels import FaultLabel
from fault_detector_node.tooth_trend import HORIZONS, signature, similarity

from helpers.pinion import POINTS, ZP, tooth_departure

# (label, ringing [cycles per pitch], decay [pitches]) of a fault's departure
FAULTS = (("root_fracture_2", 2.3, 0.8), ("root_fracture_1", 2.3, 0.5), ("flank_fracture_3", 3.1, 0.8))


def machine(seed: int, noise: float) -> tuple[int, dict]:
    rng = np.random.default_rng(seed)
    return ZP, {FaultLabel.parse(label): [tooth_departure(POINTS, ZP, seed, f, d) + noise * rng.normal(size=POINTS)
                                          for _ in range(HORIZONS[0] + 12)] for label, f, d in FAULTS}


def test_each_machine_s_fault_gives_a_template_and_the_machines_set_the_threshold():
    machines = {("a", 1, "{}"): machine(1, 0.01), ("a", 2, "{}"): machine(2, 0.05)}
    signatures, held_out = calibrate(machines)
    assert [str(label) for label in signatures.labels] == [label for label, _, _ in FAULTS] * 2
    clean = signature(tooth_departure(POINTS, ZP, 1, 2.3, 0.8), ZP)
    assert similarity(np.array(signatures.templates[0]), clean) > 0.99  # the average of the recording's windows
    # judged against the other machine only: the stage >= 2 windows (2 x 12 of each stage-2 and stage-3 recording)
    assert held_out["held_out_windows"] == 2 * 2 * 12 and held_out["held_out_type_right"] == 1.0
    alike = [similarity(signature(w, ZP), np.array(signatures.templates[3 * (1 - i)]))
             for i, (_, faults) in enumerate(machines.values())
             for w in faults[FaultLabel("root_fracture", 2)][HORIZONS[0]:]]
    assert 0.5 < signatures.threshold < np.median(alike)


def test_one_machine_cannot_set_a_threshold_at_any_number_of_operating_points():
    with pytest.raises(ValueError, match="two machines at least"):
        calibrate({("a", 1, "{}"): machine(1, 0.01), ("a", 1, '{"supply_frequency": 50.0}'): machine(1, 0.01)})
