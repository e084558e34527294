<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>drivetrain_description</name>
  <version>0.1.0</version>
  <description>The drivetrain description's file format, which the simulator and the detector both read: a YAML mapping of nested fields standing on a preset or another file (based_on).</description>
  <maintainer email="maintainers@drivetrain-twin.dev">drivetrain-twin maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
