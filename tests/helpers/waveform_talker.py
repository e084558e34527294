"""Test helper: publish a deterministic WaveformBlock stream on /test/waveform until SIGINT.

Block n holds samples k = n*B .. n*B+B-1 of two channels: sin(k/10) and k. A subscriber can recompute every
value from first_sample_index alone.
"""
import sys

import numpy as np
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSProfile, ReliabilityPolicy

from drivetrain_ros.waveform import Waveform, to_msg
from drivetrain_interfaces.msg import WaveformBlock

BLOCK = 256
RATE = 20000.0


def expected_samples(first_index: int, count: int) -> np.ndarray:
    k = np.arange(first_index, first_index + count, dtype=np.float64)
    return np.column_stack([np.sin(k / 10.0), k])


def main():
    rclpy.init()
    node = rclpy.create_node("waveform_talker")
    pub = node.create_publisher(WaveformBlock, "/test/waveform",
                                QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    state = {"next": 0}

    def publish():
        first = state["next"]
        pub.publish(to_msg(Waveform(expected_samples(first, BLOCK), RATE, first, ("sine", "index"),
                                    ("1", "1"), stamp_ns=int(first / RATE * 1e9), frame_id="test")))
        state["next"] = first + BLOCK

    node.create_timer(0.01, publish)
    print("talker up", flush=True)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    node.destroy_node()
    rclpy.try_shutdown()
    print(f"talker published {state['next'] // BLOCK} blocks", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
