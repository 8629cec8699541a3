cmake_minimum_required(VERSION 3.20)
project(swarm_msgs C CXX)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(sensor_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/RobotObservation.msg"
  "msg/RobotCommand.msg"
  "msg/DecisionRecord.msg"
  "msg/WorldEvent.msg"
  "msg/WorldEvents.msg"
  "msg/Announce.msg"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs sensor_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
