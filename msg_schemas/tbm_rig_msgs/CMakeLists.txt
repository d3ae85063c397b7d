cmake_minimum_required(VERSION 3.16)
project(tbm_rig_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/PlcState.msg"
  "msg/BearingState.msg"
  "msg/VibrationBlock.msg"
  "msg/AccelBlock.msg"
  "srv/RunProgram.srv"
  "srv/Command.srv"
  DEPENDENCIES std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
