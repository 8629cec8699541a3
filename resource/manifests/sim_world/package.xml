<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- The manifest of the ROS package sim_world, installed as share/sim_world/package.xml
     (issue 24: `ros2 pkg xml sim_world` printed swarm_rl's). Both ROS packages come
     from the one ament_python distribution whose manifest is the top-level
     package.xml (colcon builds that one); this file describes sim_world alone and
     follows its versions (test/foundation/test_foundation_packaging.py). -->
<package format="3">
  <name>sim_world</name>
  <version>0.1.0</version>
  <description>
    The world simulator of the swarm_rl project: square walled arenas with home
    bases and pucks, simulated Krembot robots (pymunk physics, 8 range sensors),
    and the arena node (executable arena) that publishes each robot's observation
    and takes each robot's command, in lockstep or in real time.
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

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
