"""ROS 2 adapter of the gear pair simulation."""
from rclpy.node import Node

from drivetrain_bringup.node_main import run_node

DESCRIPTION = """gear_sim_node: 6-DOF spur gear pair with time-varying mesh stiffness and tooth faults;
publishes the simulated accelerometer stream and the fault ground truth.

Status: the node starts and registers on the graph; the gear dynamics are not implemented yet (issues 4 and
5), so it publishes nothing."""


class GearSimNode(Node):
    def __init__(self):
        super().__init__("gear_sim_node")
        self.get_logger().warning("gear dynamics not implemented yet: this node publishes nothing")


def main(argv=None):
    return run_node(GearSimNode, DESCRIPTION, argv)
