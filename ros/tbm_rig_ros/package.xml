<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- The ROS 2 package tbm_rig_ros (colcon, `ros2 run tbm_rig_ros <node>`). Its Python package is
     the repository's tbm_rig_ros/ (the symlink beside this file); version and dependencies follow
     ../../pyproject.toml (tests/system/test_colcon_workspace.py keeps them in step). -->
<package format="3">
  <name>tbm_rig_ros</name>
  <version>0.1.0</version>
  <description>Emulator of a TBM disc-cutter bearing test rig: PLC, bearing simulator, DH5980 accelerometers, temperature probe, MCAP recorder and player.</description>
  <maintainer email="tbm-rig-ros@example.com">tbm-rig-ros developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>tbm_rig_msgs</exec_depend>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-rich</exec_depend>
  <!-- pip keys; mcap-ros2-support brings mcap. zlib-ng has no rosdep key: pip install zlib-ng -->
  <exec_depend>mcap-ros2-support</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
