"""Start-up values an executable cannot work with: a one-line refusal with the reason and exit status 2."""
import subprocess
import sys
import time

import pytest

from drivetrain_lab.graph import fresh_domain, start_node, stop

REFUSALS = [
    ("gear_sim_node", {"fault_type": "banana"}, "fault_type must be one of healthy, root_fracture"),
    ("gear_sim_node", {"fault_type": "root_fracture"}, "root_fracture has stages 1, 2, 3, 4; got 0"),
    ("gear_sim_node", {"fault_type": "interior_fatigue", "fault_stage": 3}, "interior_fatigue has stages 1, 2"),
    ("fault_detector_node", {"model_file": "/nonexistent/model.json"}, "cannot read the classifier model"),
    ("fault_detector_node", {"baseline_file": "/nonexistent/baseline.json"}, "cannot read the baseline"),
    ("motor_node", {"drivetrain": "/nonexistent/machine.yaml"}, "/nonexistent/machine.yaml: neither a preset "
                                                               "(paper"),
    ("gear_sim_node", {"drivetrain": "no_such_preset"}, "no_such_preset: neither a preset (paper"),
    ("fault_detector_node", {"drivetrain": "no_such_preset"}, "drivetrain no_such_preset: neither a preset (paper"),
    ("fault_detector_node", {"channel": "banana"}, "channel 'banana': gear/acceleration has pinion_accel_x, "
                                                   "pinion_accel_y, gear_accel_x, gear_accel_y"),
    ("drivetrain_bags", {"executable_name": "recorder", "bag": "/proc/no/such/bag"}, "No such file or directory"),
    ("drivetrain_bags", {"executable_name": "recorder", "bag": "/tmp", "compression": "zstd"},
     "/tmp exists: a bag is written into a new directory"),
    ("drivetrain_bags", {"executable_name": "recorder", "bag": "/tmp/never_written", "compression": "banana"},
     "compression must be 'none' or 'zstd', got 'banana'"),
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


@pytest.mark.parametrize("package", ["motor_node", "gear_sim_node", "fault_detector_node"])
def test_a_description_with_a_bad_field_is_refused_naming_the_field(package, tmp_path):
    machine = tmp_path / "machine.yaml"
    machine.write_text("drivetrain:\n  pair:\n    pinion:\n      teeth: twenty-one\n")
    proc = start_node(package, fresh_domain(), drivetrain=str(machine))
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 2 and "Traceback" not in out, out
    assert "drivetrain.pair.pinion.teeth: expected a" in out, out


def test_a_whole_number_for_a_floating_point_parameter_is_taken_as_that_number():
    proc = start_node("gear_sim_node", fresh_domain(), load_torque=2000, noise_std=0)
    try:
        deadline = time.monotonic() + 60
        line = ""
        while "gear pair ready" not in line and time.monotonic() < deadline:
            line = proc.stdout.readline()
    finally:
        code, out = stop(proc)
    assert "load 2000.0 N m" in line, line + out
    assert code == 0 and "Traceback" not in out, out


BLAS_PROBE = """
import sys
import numpy, scipy.linalg  # the BLAS libraries a node has loaded by the time it is made
from threadpoolctl import threadpool_info
from drivetrain_ros.node_main import StartupRefused, run_node

def make_node():
    raise StartupRefused("BLAS threads " + " ".join(str(pool["num_threads"]) for pool in threadpool_info()
                                                    if pool["user_api"] == "blas"))

sys.exit(run_node(make_node, "the BLAS threads a node is made with", ["blas_probe"]))
"""


def test_every_executable_makes_its_node_with_its_blas_on_one_thread():
    # the graph's nodes share the cores: a BLAS spread over every core waits for the cores the others hold
    # (drivetrain_ros.blas); run_node, which every executable starts through, holds it to one thread
    proc = subprocess.run([sys.executable, "-c", BLAS_PROBE], capture_output=True, text=True, timeout=60)
    threads = proc.stderr.split("BLAS threads ")[-1].split()
    assert proc.returncode == 2 and len(threads) >= 2, proc.stderr  # numpy's and scipy's
    assert set(threads) == {"1"}, proc.stderr
