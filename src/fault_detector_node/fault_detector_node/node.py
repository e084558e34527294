"""ROS 2 adapter of the gear fault diagnostics."""
from rclpy.node import Node

from drivetrain_bringup.node_main import run_node

DESCRIPTION = """fault_detector_node: sideband and phase-space diagnostics of the accelerometer stream;
publishes FaultReport on /detector/report and DiagnosticArray on /diagnostics.

Status: the node starts and registers on the graph; the diagnostics are not implemented yet (issue 6), so it
publishes nothing."""


class FaultDetectorNode(Node):
    def __init__(self):
        super().__init__("fault_detector_node")
        self.get_logger().warning("diagnostics not implemented yet: this node publishes nothing")


def main(argv=None):
    return run_node(FaultDetectorNode, DESCRIPTION, argv)
