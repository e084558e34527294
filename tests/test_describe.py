"""python -m drivetrain_lab.describe: the derived figures of a preset, as a user runs it (a real process)."""
import math
import subprocess
import sys

import pytest

from drivetrain_model.geometry import MeshGeometry
from drivetrain_model.parameters import DrivetrainConfig


def describe(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drivetrain_lab.describe", *args], capture_output=True, text=True,
                          timeout=120)


def test_the_paper_preset_prints_its_figures_in_si_units():
    done = describe("paper")
    assert done.returncode == 0, done.stderr
    figures = {}
    for line in done.stdout.splitlines():
        name, value = line.split(": ", 1)
        figures[name] = float(value.split()[0])
    config = DrivetrainConfig()
    assert figures["contact_ratio"] == pytest.approx(MeshGeometry(config.pair).contact_ratio, rel=1e-5)
    assert figures["pinion_base_radius"] == pytest.approx(21 * 8e-3 / 2 * math.cos(math.radians(20)), rel=1e-5)
    # the mesh line sits at z_1 f_r1, the gear turns z_1 / z_2 as fast, 4-pole: f_r1 = (1 - s) f / 2
    assert figures["mesh_frequency"] == pytest.approx(21 * figures["pinion_shaft_frequency"], rel=1e-5)
    assert figures["gear_shaft_frequency"] == pytest.approx(figures["pinion_shaft_frequency"] * 21 / 57, rel=1e-5)
    assert figures["pinion_shaft_frequency"] == pytest.approx((1 - figures["rated_slip"]) * 30.0, rel=1e-5)
    # the nameplate's 1760 rpm within 1 %: the circuit of Table 5 at the rated torque
    assert figures["pinion_shaft_frequency"] * 60 == pytest.approx(1760.0, rel=0.01)
    assert figures["rated_motor_torque"] == pytest.approx(figures["rated_load_torque"] * 21 / 57, rel=1e-5)
    assert 1000.0 < figures["torsional_mesh_mode"] < 5000.0
    assert figures["mesh_stiffness_over_iso6336"] == pytest.approx(
        figures["mean_mesh_stiffness_per_width"] / figures["iso6336_c_gamma_alpha"], rel=1e-4)


def test_a_description_file_is_described_and_a_bad_one_refused_in_one_line_with_exit_2(tmp_path):
    machine = tmp_path / "machine.yaml"
    machine.write_text("drivetrain:\n  pair:\n    pinion:\n      teeth: 23\n")
    done = describe(str(machine))
    assert done.returncode == 0, done.stderr
    figures = dict(line.split(": ", 1) for line in done.stdout.splitlines())
    assert figures["pinion_teeth"] == "23"
    assert float(figures["mesh_frequency"].split()[0]) == pytest.approx(
        23 * float(figures["pinion_shaft_frequency"].split()[0]), rel=1e-5)
    presets = "paper, paper_realistic, small_50hz, small_50hz_realistic"
    for args, said in [(("no_such_machine",), f"describe: no_such_machine: neither a preset ({presets}) nor a file"),
                       (("paper", "paper"), f"describe: one preset ({presets}) or one description file; got 2")]:
        done = describe(*args)
        assert done.returncode == 2 and done.stdout == ""
        assert done.stderr.strip() == said
    broken = tmp_path / "broken.yaml"
    broken.write_text("drivetrain:\n  motor:\n    pole_pairs: two\n")
    done = describe(str(broken))
    assert done.returncode == 2
    assert done.stderr.strip() == (f"describe: {broken}: drivetrain.motor.pole_pairs: expected a whole number, "
                                   "got 'two'")
