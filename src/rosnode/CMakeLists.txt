# The executor as a robot runs it (live_executor.cpp: ROS-free, always built with the simulator,
# which provides reproduce's MP pieces it reuses) and, with SEQSYNC_BUILD_ROS, the ROS 1 nodes
# behind `seqsync ros executor` and `seqsync ros sim` (docs/ros.md).
include(${PROJECT_SOURCE_DIR}/src/sim/mujoco.cmake)
seqsync_add_stage(live SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/live_executor.cpp DEPS seqsync::eval)

if(SEQSYNC_BUILD_ROS)
  if(NOT TARGET PkgConfig::ROSCPP)
    message(FATAL_ERROR "SEQSYNC_BUILD_ROS is ON but roscpp was not found (scripts/install_deps.sh installs libroscpp-dev)")
  endif()
  # Not installed as a library: it is the CLI's (and the benchmark's) ROS layer.
  add_library(seqsync_rosnode STATIC ${CMAKE_CURRENT_SOURCE_DIR}/ros_common.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/executor_node.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sim_node.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/latency_bench.cpp)
  target_link_libraries(seqsync_rosnode PUBLIC seqsync_live seqsync_rosio PkgConfig::ROSCPP
    PRIVATE mujoco::mujoco seqsync_warnings)
  target_include_directories(seqsync_rosnode PUBLIC ${PROJECT_SOURCE_DIR}/include)
  # ROS 1's generated message headers use std::allocator<void>::rebind, which C++20 removed: the
  # sources that include ROS headers are C++17 (nodes.hpp, their interface, includes no ROS).
  set_target_properties(seqsync_rosnode PROPERTIES CXX_STANDARD 17)
  if(TARGET seqsync)
    # seqsync parses `ros executor|sim` and runs seqsync-ros, the one program that links roscpp
    # (app/ros_nodes.hpp): every other seqsync process starts without loading ROS.
    target_sources(seqsync PRIVATE ${PROJECT_SOURCE_DIR}/app/cmd_ros_nodes.cpp)
    target_compile_definitions(seqsync PRIVATE SEQSYNC_WITH_ROS=1)
    add_executable(seqsync-ros ${PROJECT_SOURCE_DIR}/app/ros_main.cpp ${PROJECT_SOURCE_DIR}/app/cmd_ros_nodes.cpp
      ${PROJECT_SOURCE_DIR}/app/cli_common.cpp ${PROJECT_SOURCE_DIR}/app/cmd_teach.cpp)
    target_link_libraries(seqsync-ros PRIVATE seqsync_rosnode seqsync::execute seqsync::teach seqsync::segment
      seqsync::sim seqsync::eval CLI11::CLI11 nlohmann_json::nlohmann_json seqsync_warnings)
    target_compile_definitions(seqsync-ros PRIVATE SEQSYNC_WITH_SIM=1 SEQSYNC_WITH_ROS=1)
    add_dependencies(seqsync seqsync-ros)
    install(TARGETS seqsync-ros RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
