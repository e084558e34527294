<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fault_detector_node</name>
  <version>0.1.0</version>
  <description>Sideband and phase-space gear fault diagnostics on accelerometer streams, live and on recorded bags.</description>
  <maintainer email="maintainers@drivetrain-twin.dev">drivetrain-twin maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>drivetrain_interfaces</exec_depend>
  <exec_depend>drivetrain_ros</exec_depend>
  <exec_depend>drivetrain_bags</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>drivetrain_description</exec_depend>
  <exec_depend>ament_index_python</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
