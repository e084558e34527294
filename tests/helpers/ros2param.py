"""Test helper: the requests `ros2 param set/get/dump/load` make (ros2param, Jazzy), from a node of the test.

- set NODE NAME VALUE: one SetParameters request holding one parameter, VALUE typed by YAML parsing
  (``5`` an integer, ``5.0`` a double, ``true`` a bool, anything else a string);
- dump NODE: ListParameters, then GetParameters for the listed names, in alphabetical order;
- load NODE FILE: one SetParameters request with the file's ``ros__parameters`` in file order (not atomic:
  the node takes them one at a time).
"""
from __future__ import annotations

import rclpy
import rclpy.executors
import yaml
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters
from rclpy.parameter import parameter_value_to_python

TIMEOUT = 10.0  # [s]


def cli_value(text: str) -> ParameterValue:
    """A value typed the way ros2param's get_parameter_value types the command line's text."""
    try:
        parsed = yaml.safe_load(text)
    except yaml.YAMLError:
        parsed = text
    return python_value(parsed if isinstance(parsed, (bool, int, float)) else str(text))


def python_value(value) -> ParameterValue:
    if isinstance(value, bool):
        return ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value)
    if isinstance(value, int):
        return ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=value)
    if isinstance(value, float):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return ParameterValue(type=ParameterType.PARAMETER_STRING_ARRAY, string_array_value=value)
    return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=str(value))


class Ros2Param:
    """`ros2 param` for one target node, through its parameter services, from a node of its own (a context of
    its own on ``domain``, as the CLI's daemon-less node is)."""

    def __init__(self, domain: int, target: str):
        from rclpy.context import Context

        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node("ros2param_like", context=self.context)
        self.target = target
        node = self.node
        self._set = node.create_client(SetParameters, f"{target}/set_parameters")
        self._get = node.create_client(GetParameters, f"{target}/get_parameters")
        self._list = node.create_client(ListParameters, f"{target}/list_parameters")
        for client in (self._set, self._get, self._list):
            assert client.wait_for_service(timeout_sec=30.0), f"{target}'s parameter services not found"

    def close(self) -> None:
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def _call(self, client, request):
        future = client.call_async(request)
        executor = rclpy.executors.SingleThreadedExecutor(context=self.context)
        executor.add_node(self.node)
        try:
            executor.spin_until_future_complete(future, timeout_sec=TIMEOUT)
        finally:
            executor.remove_node(self.node)
            # shut down while the context lives: left to the garbage collector, its finalizer meets a context
            # already shut down and raises (rclpy's "cannot use Destroyable" at the end of the test session)
            executor.shutdown()
        assert future.done() and future.result() is not None, f"no answer from {self.target}"
        return future.result()

    def set(self, name: str, text: str):
        """`ros2 param set TARGET NAME TEXT`: the SetParametersResult."""
        request = SetParameters.Request(parameters=[Parameter(name=name, value=cli_value(text))])
        return self._call(self._set, request).results[0]

    def get(self, *names: str) -> dict:
        response = self._call(self._get, GetParameters.Request(names=list(names)))
        return {n: parameter_value_to_python(v) for n, v in zip(names, response.values)}

    def dump(self) -> str:
        """`ros2 param dump TARGET`: the YAML text it writes."""
        names = sorted(self._call(self._list, ListParameters.Request()).result.names)
        values = self.get(*names)
        return yaml.safe_dump({self.target: {"ros__parameters": values}}, sort_keys=True)

    def load(self, text: str) -> list:
        """`ros2 param load TARGET FILE` with the file's text: one SetParametersResult per parameter."""
        parameters = yaml.safe_load(text)[self.target]["ros__parameters"]
        request = SetParameters.Request(parameters=[Parameter(name=n, value=python_value(v))
                                                    for n, v in parameters.items()])
        return list(self._call(self._set, request).results)
