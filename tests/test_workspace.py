"""The workspace is a real ROS 2 Jazzy workspace; DDS carries our messages across processes."""
import os
import re
import subprocess

import numpy as np
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy

from conftest import HELPERS, PYTHON, spin_until, start_process, stop_process

EXECUTABLES = {"motor_node": "motor_node", "gear_sim_node": "gear_sim_node",
               "fault_detector_node": "fault_detector_node"}


def test_waveform_blocks_cross_processes_on_fast_dds(ros_node):
    import rclpy
    from drivetrain_ros.waveform import from_msg
    from drivetrain_interfaces.msg import WaveformBlock
    from helpers.waveform_talker import BLOCK, RATE, expected_samples

    assert rclpy.get_rmw_implementation_identifier() == "rmw_fastrtps_cpp"
    received = []
    sub = ros_node.create_subscription(WaveformBlock, "/test/waveform", received.append,
                                 QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    talker = start_process(PYTHON, str(HELPERS / "waveform_talker.py"))
    try:
        # Discovery can take seconds; wait on the subscriber's own view of the publisher, then on data.
        assert spin_until(ros_node, lambda: sub.get_publisher_count() > 0, timeout=20), "talker never discovered"
        assert spin_until(ros_node, lambda: len(received) >= 30, timeout=20), f"only {len(received)} blocks arrived"
    finally:
        code, out = stop_process(talker)
    assert code == 0, out
    assert "talker published" in out

    blocks = [from_msg(m, expected_names=("sine", "index")) for m in received]
    firsts = [b.first_sample_index for b in blocks]
    # Reliable delivery once matched: the indices that arrived after the first are consecutive.
    assert np.all(np.diff(firsts) == BLOCK), firsts
    for block in blocks:
        assert block.sample_rate == RATE
        assert block.channel_names == ("sine", "index")
        assert block.stamp_ns == int(block.first_sample_index / RATE * 1e9)
        np.testing.assert_array_equal(block.samples, expected_samples(block.first_sample_index, BLOCK))


@pytest.mark.parametrize("package", sorted(EXECUTABLES))
def test_ament_index_finds_each_executable_where_ros2_run_looks(package, ros_node):
    from ament_index_python.packages import get_package_prefix, get_package_share_directory

    prefix = get_package_prefix(package)
    executable = os.path.join(prefix, "lib", package, EXECUTABLES[package])
    assert os.access(executable, os.X_OK), f"{executable} missing or not executable"
    assert os.path.isfile(os.path.join(get_package_share_directory(package), "package.xml"))

    help_run = subprocess.run([executable, "--help"], capture_output=True, text=True, timeout=30)
    assert help_run.returncode == 0, help_run.stderr
    # what it does and how far it is implemented: its parameters, or the status of a node still to come
    assert re.search(r"^(Parameters|Status):", help_run.stdout, re.MULTILINE), help_run.stdout

    proc = start_process(executable)
    try:
        appeared = spin_until(ros_node, lambda: package in ros_node.get_node_names(), timeout=20)
    finally:
        code, out = stop_process(proc)
    assert appeared, f"{package} did not appear on the graph:\n{out}"
    assert code == 0, out
    assert "Traceback" not in out
