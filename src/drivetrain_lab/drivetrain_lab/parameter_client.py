"""A third process: set (or get) parameters of a running node through its parameter service.

Usage: set_parameters NODE name:=value [name:=value ...]   (values parsed as YAML: 4, 0.5, healthy)
All parameters go in one SetParametersAtomically call. Prints one JSON line {"successful": ..., "reason": ...}.
       set_parameters --get NODE name [name ...]   prints {"name": value, ...} (or {"error": ...})
(``python -m drivetrain_lab.parameter_client`` runs the same.)
"""
import json
import sys

import rclpy
import yaml
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rcl_interfaces.msg import Parameter as Parameter_msg


ATTEMPTS = 3
ATTEMPT_TIMEOUT = 10.0  # [s]


def answer(node, request):
    """The service's response, asking again when none comes: a request sent just after discovery can lose
    its response while the client's response reader is not matched yet (ros2/rmw_fastrtps#390). Both calls
    here are idempotent. None if every attempt went unanswered."""
    for _ in range(ATTEMPTS):
        future = request()
        rclpy.spin_until_future_complete(node, future, timeout_sec=ATTEMPT_TIMEOUT)
        if future.done() and future.result() is not None:
            return future.result()
        future.cancel()
    return None


def main(argv=None):
    argv = sys.argv if argv is None else argv
    get = argv[1] == "--get"
    node_name, items = (argv[2], argv[3:]) if get else (argv[1], argv[2:])
    rclpy.init()
    node = rclpy.create_node("test_parameter_setter")
    client = AsyncParameterClient(node, node_name)
    silent = f"no answer from {node_name}'s parameter service in {ATTEMPTS} attempts of {ATTEMPT_TIMEOUT:g} s"
    if not client.wait_for_services(timeout_sec=20.0):
        print(json.dumps({"successful": False, "reason": "parameter services not found"}), flush=True)
        return 1
    if get:
        response = answer(node, lambda: client.get_parameters(items))
        if response is None:
            print(json.dumps({"error": silent}), flush=True)
            return 1
        values = [Parameter.from_parameter_msg(Parameter_msg(name=n, value=v)).value
                  for n, v in zip(items, response.values)]
        print(json.dumps(dict(zip(items, values))), flush=True)
    else:
        params = []
        for item in items:
            name, text = item.split(":=", 1)
            params.append(Parameter(name, value=yaml.safe_load(text)))
        response = answer(node, lambda: client.set_parameters_atomically(params))
        if response is None:
            print(json.dumps({"successful": False, "reason": silent}), flush=True)
            return 1
        print(json.dumps({"successful": response.result.successful, "reason": response.result.reason}), flush=True)
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
