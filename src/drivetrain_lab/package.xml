<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>drivetrain_lab</name>
  <version>0.1.0</version>
  <description>The drivetrain-twin lab: runs the graph as processes and talks to it as the ros2 CLI does, generates labelled signatures with the model, calibrates and evaluates the detector, records the committed bags.</description>
  <maintainer email="maintainers@drivetrain-twin.dev">drivetrain-twin maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>drivetrain_interfaces</exec_depend>
  <exec_depend>drivetrain_ros</exec_depend>
  <exec_depend>drivetrain_bags</exec_depend>
  <exec_depend>drivetrain_model</exec_depend>
  <exec_depend>fault_detector_node</exec_depend>
  <exec_depend>motor_node</exec_depend>
  <exec_depend>gear_sim_node</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <exec_depend>python3-foxglove-sdk-pip</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-pyarrow</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
