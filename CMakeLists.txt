cmake_minimum_required(VERSION 3.25)
project(seqsync VERSION 0.1.0 LANGUAGES CXX)

# seqsync: learning sequential bimanual skills with synchronisation points.
# One library target per pipeline stage; the CLI `seqsync` is a thin layer over them.

option(SEQSYNC_BUILD_TESTS "Build the unit tests" ON)
option(SEQSYNC_BUILD_CLI "Build the seqsync command-line tool" ON)
option(SEQSYNC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SEQSYNC_BUILD_SIM "Build the MuJoCo simulation stage (needs libmujoco-dev)" ON)
option(SEQSYNC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SEQSYNC_BUILD_PYTHON "Build the Python bindings (pybind11, /usr/bin/python3)" ON)
option(SEQSYNC_BUILD_EXAMPLES "Build the C++ examples (examples/)" ON)
# `mpirun -n N seqsync eval|sweep` spreads the trials over the processes (app/distributed.cpp; only
# the command-line tool links MPI). On when an MPI library (Debian: libopenmpi-dev) is found.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only (the C++ bindings are deprecated)
find_package(MPI QUIET COMPONENTS CXX)
option(SEQSYNC_BUILD_MPI "Build the CLI's evaluation across MPI processes (needs an MPI library)" ${MPI_CXX_FOUND})
# `seqsync ros executor|sim` (src/rosnode/, docs/ros.md): ROS 1 nodes over roscpp. On when Debian's
# roscpp (pkg-config) and the message headers the nodes use are found; catkin is not needed.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ROSCPP QUIET IMPORTED_TARGET roscpp)
endif()
set(_seqsync_ros_found ${ROSCPP_FOUND})
foreach(_h std_msgs/String.h std_msgs/Bool.h std_msgs/Float64.h std_msgs/Empty.h geometry_msgs/PointStamped.h
        geometry_msgs/PoseStamped.h sensor_msgs/JointState.h tf2_msgs/TFMessage.h
        diagnostic_msgs/DiagnosticArray.h rosgraph_msgs/Clock.h)
  string(MAKE_C_IDENTIFIER "SEQSYNC_ROS_${_h}" _var)
  find_path(${_var} ${_h})
  if(NOT ${_var})
    set(_seqsync_ros_found OFF)
  endif()
endforeach()
option(SEQSYNC_BUILD_ROS "Build the ROS 1 nodes (seqsync ros executor|sim; needs roscpp and the message -dev packages)"
  ${_seqsync_ros_found})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# The CLI lands at build/seqsync.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
find_path(LIBLINEAR_INCLUDE_DIR linear.h REQUIRED)
find_library(LIBLINEAR_LIBRARY linear REQUIRED)

add_library(seqsync_warnings INTERFACE)
target_compile_options(seqsync_warnings INTERFACE -Wall -Wextra -Wpedantic)
# g++ 12 reports false -Wrestrict positives inside libstdc++'s string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(seqsync_warnings INTERFACE -Wno-restrict)
endif()
if(SEQSYNC_SANITIZE)
  target_compile_options(seqsync_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(seqsync_warnings INTERFACE -fsanitize=address,undefined)
endif()

configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/seqsync/version.hpp @ONLY)

# seqsync_add_stage(NAME SOURCES... DEPS ...): one library per pipeline stage.
function(seqsync_add_stage name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(seqsync_${name} ${ARG_SOURCES})
  add_library(seqsync::${name} ALIAS seqsync_${name})
  target_include_directories(seqsync_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(seqsync_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:seqsync_warnings>)
  set_target_properties(seqsync_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  install(TARGETS seqsync_${name} EXPORT seqsyncTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# Pipeline: data -> sequence -> sync -> learn -> execute; teach generates data.
seqsync_add_stage(data SOURCES src/data/error.cpp src/data/demo_set.cpp src/data/csv.cpp src/data/task_json.cpp src/data/json_util.cpp src/data/json_field.cpp src/data/atomic_output.cpp src/data/goals.cpp src/data/text_fields.cpp src/data/parallel.cpp src/data/speed.cpp src/data/memory.cpp src/data/page_buffer.cpp src/data/interrupt.cpp src/data/option_text.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE_DEPS Threads::Threads)
seqsync_add_stage(sequence SOURCES src/sequence/sequence_graph.cpp DEPS seqsync::data)
seqsync_add_stage(sync SOURCES src/sync/sync_points.cpp src/sync/order_constraints.cpp src/sync/sync_json.cpp
  DEPS seqsync::sequence)
file(GLOB SEQSYNC_CLASSIFIER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/learn/classifiers/*.cpp)  # one file per classifier row
seqsync_add_stage(learn SOURCES src/learn/classifier.cpp src/learn/classifier_registry.cpp ${SEQSYNC_CLASSIFIER_SOURCES} src/learn/decision.cpp src/learn/switch_score.cpp src/learn/learner.cpp src/learn/hierarchy.cpp src/learn/skill_model.cpp src/learn/graph_dot.cpp src/learn/model_io.cpp
  DEPS seqsync::sync PRIVATE_DEPS nlohmann_json::nlohmann_json ${LIBSVM_LIBRARY} ${LIBLINEAR_LIBRARY} Threads::Threads)
target_include_directories(seqsync_learn PRIVATE ${LIBSVM_INCLUDE_DIR} ${LIBLINEAR_INCLUDE_DIR})
seqsync_add_stage(execute SOURCES src/execute/executor.cpp DEPS seqsync::learn)
seqsync_add_stage(teach SOURCES src/teach/kinematic_teacher.cpp DEPS seqsync::data)
# Robot I/O without ROS (issue 14): the topic map, tf chaining, resampling and the import of rosbags
# (read through Debian's python3-rosbag at run time; docs/ros_bags.md). ROS-free, MuJoCo-free.
seqsync_add_stage(rosio SOURCES src/ros/topic_map.cpp src/ros/bag.cpp src/ros/bag_import.cpp DEPS seqsync::data)
# The bag script: installed beside the models, found from the build tree through this path.
target_compile_definitions(seqsync_rosio PRIVATE
  SEQSYNC_ROSBAG_SOURCE_SCRIPT="${PROJECT_SOURCE_DIR}/python/ros/seqsync_rosbag.py")
install(PROGRAMS python/ros/seqsync_rosbag.py DESTINATION ${CMAKE_INSTALL_DATADIR}/seqsync/python)

install(DIRECTORY include/seqsync DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/generated/seqsync/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/seqsync)
install(EXPORT seqsyncTargets NAMESPACE seqsync:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seqsync)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/seqsyncConfig.cmake.in ${CMAKE_BINARY_DIR}/seqsyncConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seqsync)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/seqsyncConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/seqsyncConfig.cmake ${CMAKE_BINARY_DIR}/seqsyncConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seqsync)

if(SEQSYNC_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  add_executable(seqsync app/main.cpp app/cli_common.cpp app/cmd_sync_points.cpp app/cmd_learn.cpp
    app/cmd_replay.cpp app/cmd_graph.cpp app/cmd_generate.cpp app/cmd_bench.cpp app/distributed.cpp app/cmd_ros.cpp)
  target_link_libraries(seqsync PRIVATE seqsync::execute seqsync::teach seqsync::rosio CLI11::CLI11 nlohmann_json::nlohmann_json seqsync_warnings)
  if(SEQSYNC_BUILD_MPI)
    # The MPI calls live in a module the executable opens only under an MPI launcher
    # (app/mpi_transport.hpp): every other seqsync process starts without loading Open MPI.
    find_package(MPI REQUIRED COMPONENTS CXX)
    add_library(seqsync_mpi MODULE app/mpi_transport.cpp)
    target_link_libraries(seqsync_mpi PRIVATE MPI::MPI_CXX seqsync_warnings)
    set_target_properties(seqsync_mpi PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
      CXX_VISIBILITY_PRESET hidden)
    file(RELATIVE_PATH _seqsync_mpi_dir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/seqsync)
    target_link_libraries(seqsync PRIVATE ${CMAKE_DL_LIBS})
    target_compile_definitions(seqsync PRIVATE SEQSYNC_WITH_MPI=1 SEQSYNC_MPI_MODULE_DIR="${_seqsync_mpi_dir}")
    add_dependencies(seqsync seqsync_mpi)
    install(TARGETS seqsync_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/seqsync)
  endif()
  # Under the sanitizers the command-line layer (option parsing, printing) is compiled without
  # optimisation, as the test programs are (tests/CMakeLists.txt): the libraries under test keep
  # the build's -O1, and CI's longest stage compiles in less time.
  if(SEQSYNC_SANITIZE)
    target_compile_options(seqsync PRIVATE -O0)
  endif()
  install(TARGETS seqsync RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Stages with their own CMakeLists.txt; each adds its library and, when the CLI is built, its
# subcommands (target_sources(seqsync ...)).
add_subdirectory(src/segment)
if(SEQSYNC_BUILD_SIM)
  add_subdirectory(src/sim)
  add_subdirectory(src/eval)
  add_subdirectory(src/rosnode)
endif()

# seqsync-bench: the program behind `seqsync bench` (app/cmd_bench.cpp runs it from the folder of
# the seqsync executable). It replaces malloc to count allocations (bench/malloc_counter.hpp), so it
# is a program of its own: the shipped seqsync keeps the system allocator
# (tests/app/no_malloc_override_test.sh checks it). Built with the CLI, whatever SEQSYNC_BUILD_BENCH.
if(SEQSYNC_BUILD_CLI)
  add_executable(seqsync-bench bench/seqsync_bench.cpp app/cli_common.cpp)
  target_link_libraries(seqsync-bench PRIVATE seqsync::execute seqsync::teach seqsync::segment CLI11::CLI11
    nlohmann_json::nlohmann_json seqsync_warnings)
  if(TARGET seqsync_eval)
    target_link_libraries(seqsync-bench PRIVATE seqsync::sim seqsync::eval)
    target_compile_definitions(seqsync-bench PRIVATE SEQSYNC_WITH_SIM=1)
  endif()
  # The ROS section (bench --json's "ros"): the executor node's latency over loopback.
  if(TARGET seqsync_rosnode)
    target_link_libraries(seqsync-bench PRIVATE seqsync_rosnode)
    target_compile_definitions(seqsync-bench PRIVATE SEQSYNC_WITH_ROS=1)
  endif()
  # Building seqsync builds the program its bench subcommand runs.
  add_dependencies(seqsync seqsync-bench)
  install(TARGETS seqsync-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(SEQSYNC_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(SEQSYNC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python module (python/). Not with the sanitizers: ASan in an extension module needs the
# runtime preloaded into the interpreter (docs/python.md).
if(SEQSYNC_BUILD_PYTHON AND NOT SEQSYNC_SANITIZE)
  add_subdirectory(python)
endif()
if(SEQSYNC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
