# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
# The interface package of aeroassist_ros (ament_cmake + rosidl). Built by `colcon build` in a
# workspace, or into a virtual environment by `make setup` (interfaces/build.py).
cmake_minimum_required(VERSION 3.10)
project(aeroassist_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(trajectory_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/VehicleState.msg"
  "msg/VehicleControls.msg"
  "msg/FlightOutputs.msg"
  "msg/GuidanceCommands.msg"
  "msg/PlanSummary.msg"
  "action/PlanPlaneChange.action"
  DEPENDENCIES builtin_interfaces std_msgs trajectory_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
