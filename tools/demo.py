"""`make demo`: what the project can show today, said plainly while it runs.

The node graph (issues 5-7) is not built yet, so this demo starts the three executables as real ROS 2
processes on Fast DDS, shows that they register on the graph, and, where the physics library exists, prints
and plots what it computes.
"""
import os
import subprocess
import sys
import time

os.environ.setdefault("ROS_DOMAIN_ID", str(10 + os.getpid() % 200))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

import rclpy  # noqa: E402
from ament_index_python.packages import get_package_prefix  # noqa: E402

EXECUTABLES = ("motor_node", "gear_sim_node", "fault_detector_node")


def say(text: str) -> None:
    print(f"[demo] {text}", flush=True)


def show_graph() -> None:
    say("starting the three executables from the workspace (what `ros2 run <pkg> <exe>` starts)")
    procs = [subprocess.Popen([os.path.join(get_package_prefix(p), "lib", p, p)], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True) for p in EXECUTABLES]
    rclpy.init()
    node = rclpy.create_node("demo_observer")
    deadline = time.monotonic() + 20
    seen = set()
    while time.monotonic() < deadline and not seen.issuperset(EXECUTABLES):
        rclpy.spin_once(node, timeout_sec=0.2)
        seen = set(node.get_node_names())
    say(f"nodes on the graph (domain {os.environ['ROS_DOMAIN_ID']}): {', '.join(sorted(seen & set(EXECUTABLES)))}")
    for proc in procs:
        proc.send_signal(subprocess.signal.SIGINT)
    for proc, name in zip(procs, EXECUTABLES):
        out, _ = proc.communicate(timeout=10)
        last = out.strip().splitlines()[-1] if out.strip() else ""
        say(f"{name} exited with {proc.returncode}; it said: {last}")
    node.destroy_node()
    rclpy.shutdown()


def main() -> int:
    show_graph()
    say("the co-simulation, detector and bag replay arrive with issues 4-7; nothing else to show yet")
    return 0


if __name__ == "__main__":
    sys.exit(main())
