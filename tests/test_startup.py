"""Start-up values an executable cannot work with: a one-line refusal with the reason and exit status 2."""
import pytest

from drivetrain_lab.graph import fresh_domain, start_node

REFUSALS = [
    ("gear_sim_node", {"fault_type": "banana"}, "fault_type must be one of healthy, root_fracture"),
    ("gear_sim_node", {"fault_type": "root_fracture"}, "root_fracture has stages 1, 2, 3, 4; got 0"),
    ("gear_sim_node", {"fault_type": "interior_fatigue", "fault_stage": 3}, "interior_fatigue has stages 1, 2"),
    ("fault_detector_node", {"model_file": "/nonexistent/model.json"}, "cannot read the classifier model"),
    ("fault_detector_node", {"baseline_file": "/nonexistent/baseline.json"}, "cannot read the baseline"),
    ("motor_node", {"integration_rate": 20000.0, "carrier_frequency": 5000.0}, "too coarse"),
]


@pytest.mark.parametrize("package, params, reason", REFUSALS, ids=[f"{p}-{'-'.join(v)}" for p, v, _ in REFUSALS])
def test_a_bad_start_up_value_is_refused_in_one_line(package, params, reason):
    proc = start_node(package, fresh_domain(), **params)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 2, out
    assert "refused to start" in out and reason in out, out
    assert "Traceback" not in out, out


def test_an_unreadable_detector_model_or_baseline_is_refused(tmp_path):
    for name, text, reason in (("model_file", "{}", "incomplete or malformed"),
                               ("model_file", "not json", "is not JSON"),
                               ("baseline_file", "{}", "a baseline needs")):
        path = tmp_path / f"{name}.json"
        path.write_text(text)
        proc = start_node("fault_detector_node", fresh_domain(), **{name: str(path)})
        out, _ = proc.communicate(timeout=60)
        assert proc.returncode == 2 and reason in out and "Traceback" not in out, (name, text, out)
