<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>drivetrain_model</name>
  <version>0.1.0</version>
  <description>The drivetrain's physics without ROS: parameters, gear geometry, tooth faults, mesh stiffness (PEM), inverter, induction motor, gear dynamics kernels, accelerometers and the lock-step motor/gear exchange.</description>
  <maintainer email="maintainers@drivetrain-twin.dev">drivetrain-twin maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>drivetrain_description</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
