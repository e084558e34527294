"""Rewrite the build-machine paths that the ROS 2 PyPI wheels leave in their exported cmake targets.

The ``*__rosidl_generator_pyExport.cmake`` files shipped by the wheels list
``/opt/python/cp311-cp311/include/python3.11`` and that interpreter's numpy include directory as
INTERFACE_INCLUDE_DIRECTORIES. Those paths do not exist here, and cmake refuses to generate a project that
links such a target. This replaces them with the running interpreter's include directory and numpy's.

Usage: python fix_wheel_cmake_paths.py <venv>
"""
import pathlib
import re
import sys
import sysconfig

import numpy

BUILD_PREFIX = re.compile(r"/opt/python/cp\d+-cp\d+/include/python3\.\d+")
BUILD_NUMPY = re.compile(r"/opt/python/cp\d+-cp\d+/lib/python3\.\d+/site-packages/numpy/_core/include")


def main(venv: str) -> int:
    include = sysconfig.get_paths()["include"]
    numpy_include = numpy.get_include()
    fixed = 0
    for path in pathlib.Path(venv, "share").glob("*/cmake/*Export*.cmake"):
        text = path.read_text()
        new = BUILD_NUMPY.sub(numpy_include, BUILD_PREFIX.sub(include, text))
        if new != text:
            path.write_text(new)
            fixed += 1
    leftover = [p for p in pathlib.Path(venv, "share").glob("*/cmake/*.cmake") if "/opt/python/" in p.read_text()]
    if leftover:
        print(f"fix_wheel_cmake_paths: unhandled /opt/python paths remain in {leftover}", file=sys.stderr)
        return 1
    print(f"fix_wheel_cmake_paths: rewrote {fixed} exported cmake files", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
