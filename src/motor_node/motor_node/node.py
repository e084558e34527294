"""ROS 2 adapter of the inverter + induction motor model."""
from rclpy.node import Node

from drivetrain_bringup.node_main import run_node

DESCRIPTION = """motor_node: SPWM V/f inverter feeding a dq induction motor; publishes torque and speed.

Status: the node starts and registers on the graph; the inverter and motor model are not implemented yet
(issues 4 and 5), so it publishes nothing."""


class MotorNode(Node):
    def __init__(self):
        super().__init__("motor_node")
        self.get_logger().warning("inverter/motor model not implemented yet: this node publishes nothing")


def main(argv=None):
    return run_node(MotorNode, DESCRIPTION, argv)
