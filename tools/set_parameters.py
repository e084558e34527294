"""A third process: set (or get) parameters of a running node through its parameter service.

Usage: set_parameters.py NODE name:=value [name:=value ...]   (values parsed as YAML: 4, 0.5, healthy)
All parameters go in one SetParametersAtomically call. Prints one JSON line {"successful": ..., "reason": ...}.
       set_parameters.py --get NODE name [name ...]   prints {"name": value, ...}
"""
import json
import sys

import rclpy
import yaml
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rcl_interfaces.msg import Parameter as Parameter_msg


def main():
    get = sys.argv[1] == "--get"
    node_name, items = (sys.argv[2], sys.argv[3:]) if get else (sys.argv[1], sys.argv[2:])
    rclpy.init()
    node = rclpy.create_node("test_parameter_setter")
    client = AsyncParameterClient(node, node_name)
    if not client.wait_for_services(timeout_sec=20.0):
        print(json.dumps({"successful": False, "reason": "parameter services not found"}), flush=True)
        return 1
    if get:
        future = client.get_parameters(items)
        rclpy.spin_until_future_complete(node, future, timeout_sec=20.0)
        values = [Parameter.from_parameter_msg(Parameter_msg(name=n, value=v)).value
                  for n, v in zip(items, future.result().values)]
        print(json.dumps(dict(zip(items, values))), flush=True)
    else:
        params = []
        for item in items:
            name, text = item.split(":=", 1)
            params.append(Parameter(name, value=yaml.safe_load(text)))
        future = client.set_parameters_atomically(params)
        rclpy.spin_until_future_complete(node, future, timeout_sec=20.0)
        result = future.result().result
        print(json.dumps({"successful": result.successful, "reason": result.reason}), flush=True)
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
