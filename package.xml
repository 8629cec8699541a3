<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>swarm_rl</name>
  <version>0.1.0</version>
  <description>
    Modular reinforcement learning for cooperative robot swarms: a pymunk world
    simulator (ROS package sim_world, executable arena) and the per-robot
    controller with eight per-sensor learners and their council (ROS package
    swarm_rl, executable controller), over the contracts they share (Python
    package swarm_contracts). One ament_python distribution installs all three.
  </description>
  <maintainer email="maintainers@swarm-rl.example.org">swarm_rl maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_python</buildtool_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>swarm_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pydantic</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-pandas</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-gymnasium-pip</exec_depend>
  <!-- Keys checked against ros/rosdistro rosdep/python.yaml (commit 8468e88, 2026-08-22).
       No rosdep key there, or none at the version needed: pymunk 7.4 (its
       pymunk.batch module), numba (an llvmlite recent enough for its fma; apt's
       python3-numba is older), mcap, pyarrow, dask, distributed, pettingzoo. On a
       ROS install they come from PyPI: `pip install -r requirements-ros.txt`
       (README, "On a ROS 2 install"); test/test_foundation_packaging.py keeps the
       two lists complete and apart. -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <test_depend>mcap-ros2-support</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
