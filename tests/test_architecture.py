"""The architecture rules: import contracts (import-linter) and package manifests that declare what the code uses."""
import ast
import subprocess
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest

from conftest import REPO

SRC = REPO / "src"
PACKAGES = sorted(p.parent.name for p in SRC.glob("*/package.xml"))
# rosdep keys of the third-party Python modules the code imports
ROSDEP_KEYS = {"numpy": "python3-numpy", "scipy": "python3-scipy", "numba": "python3-numba", "yaml": "python3-yaml",
               "matplotlib": "python3-matplotlib", "rosbags": "python3-rosbags", "mcap": "python3-mcap",
               "foxglove": "python3-foxglove-sdk-pip", "tqdm": "python3-tqdm", "distributed": "python3-distributed",
               "pyarrow": "python3-pyarrow", "threadpoolctl": "python3-threadpoolctl"}
# the ROS packages a Python file may import: every package of the workspace and these from Jazzy
ROS_PACKAGES = set(PACKAGES) | {"rclpy", "rcl_interfaces", "std_msgs", "sensor_msgs", "diagnostic_msgs",
                                "rosgraph_msgs", "std_srvs", "ament_index_python", "launch", "launch_ros"}
# imported only by drivetrain_model.tooth_fem, the optional finite-element check (setup.py's "fem" extra)
OPTIONAL = {"gmsh", "skfem"}
# dependencies a package uses without an import statement: executables it runs as processes, message types it
# resolves by name (the graph's topic table), message definitions it reads (bags embed them)
NOT_IMPORTED = {"drivetrain_lab": {"motor_node", "gear_sim_node"},
                "drivetrain_bringup": {"motor_node", "gear_sim_node", "fault_detector_node"},
                "drivetrain_ros": {"sensor_msgs", "rosgraph_msgs", "std_msgs"},
                "drivetrain_bags": {"drivetrain_interfaces"}}


def test_the_import_contracts_hold():
    run = subprocess.run([str(Path(sys.executable).with_name("lint-imports")), str(REPO / ".importlinter")],
                         capture_output=True, text=True, cwd=REPO, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "0 broken" in run.stdout, run.stdout


def imported_top_levels(package: str) -> set[str]:
    names = set()
    for path in (SRC / package).rglob("*.py"):
        if path.name == "setup.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names |= {alias.name.split(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names.add(node.module.split(".")[0])
    return names


def declared(package: str) -> set[str]:
    root = ElementTree.parse(SRC / package / "package.xml").getroot()
    return {e.text for tag in ("depend", "exec_depend", "build_depend") for e in root.iter(tag)} - {None}


@pytest.mark.parametrize("package", [p for p in PACKAGES if p != "drivetrain_interfaces"])
def test_every_package_xml_declares_what_its_code_imports_and_nothing_else(package):
    imported = imported_top_levels(package) - {package} - OPTIONAL
    needed = {ROSDEP_KEYS[m] for m in imported if m in ROSDEP_KEYS} | (imported & ROS_PACKAGES)
    unknown = {m for m in imported - ROS_PACKAGES - set(ROSDEP_KEYS) if m not in sys.stdlib_module_names}
    assert not unknown, f"{package} imports {unknown}: add the rosdep key to this test and to package.xml"
    have = declared(package) - {"python3-pytest"}
    assert needed <= have, f"{package}/package.xml misses {sorted(needed - have)}"
    unused = have - needed - NOT_IMPORTED.get(package, set())
    assert not unused, f"{package}/package.xml declares {sorted(unused)}, which its code does not import"


def test_the_simulator_s_fault_types_are_the_ground_truth_message_s_and_the_detector_s():
    from drivetrain_interfaces.msg import FaultState
    from drivetrain_model.faults import FaultType
    from fault_detector_node.labels import FAULT_TYPES

    constants = {getattr(FaultState, n) for n in ("HEALTHY", "ROOT_FRACTURE", "FLANK_FRACTURE", "INTERIOR_FATIGUE")}
    assert {t.value for t in FaultType} == constants == set(FAULT_TYPES) | {FaultState.HEALTHY}


def test_a_fault_has_one_text_form_in_the_simulator_and_the_detector():
    from drivetrain_model.faults import ALL_FAULTS, Fault
    from fault_detector_node.labels import FaultLabel

    for fault in ALL_FAULTS:
        assert str(FaultLabel(fault.type.value, fault.stage)) == fault.label
        assert FaultLabel.parse(fault.label) == FaultLabel(fault.type.value, fault.stage)
        assert Fault.parse(fault.label) == fault
