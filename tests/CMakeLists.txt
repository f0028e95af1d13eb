find_package(GTest REQUIRED)
include(GoogleTest)

# seqsync_test(NAME SOURCE LIBS...): one test program per source file.
function(seqsync_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main seqsync_warnings)
  target_compile_definitions(${name} PRIVATE
    SEQSYNC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SEQSYNC_CLI="$<TARGET_FILE:seqsync>")
  # Under the sanitizers the test programs themselves are compiled without optimisation (the
  # libraries under test keep the build's -O1): with ASan and UBSan instrumentation, g++ 12 takes
  # a third of the time on a test file at -O0 (tests/app/cli_test.cpp: 35 s instead of 126 s).
  if(SEQSYNC_SANITIZE)
    target_compile_options(${name} PRIVATE -O0)
  endif()
  # Mesa's OSMesa leaks a little inside itself (tests/sim/lsan.supp): matters under the sanitizers only.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "SEQSYNC_CLI=$<TARGET_FILE:seqsync>"
    ENVIRONMENT_MODIFICATION "LSAN_OPTIONS=set:suppressions=${PROJECT_SOURCE_DIR}/tests/sim/lsan.supp")
endfunction()

seqsync_test(demo_set_test data/demo_set_test.cpp seqsync::data)
seqsync_test(csv_test data/csv_test.cpp seqsync::data)
seqsync_test(text_fields_test data/text_fields_test.cpp seqsync::data)
seqsync_test(task_json_test data/task_json_test.cpp seqsync::data)
seqsync_test(json_field_test data/json_field_test.cpp seqsync::data)
seqsync_test(atomic_output_test data/atomic_output_test.cpp seqsync::data)
seqsync_test(speed_test data/speed_test.cpp seqsync::data)
seqsync_test(memory_test data/memory_test.cpp seqsync::data)
seqsync_test(option_text_test data/option_text_test.cpp seqsync::data)
seqsync_test(parallel_test data/parallel_test.cpp seqsync::data)
seqsync_test(page_buffer_test data/page_buffer_test.cpp seqsync::data)
seqsync_test(sequence_graph_test sequence/sequence_graph_test.cpp seqsync::sequence)
seqsync_test(sync_points_test sync/sync_points_test.cpp seqsync::sync seqsync::teach)
seqsync_test(sync_real_demonstrations_test sync/real_demonstrations_test.cpp seqsync::sync seqsync::teach)
seqsync_test(classifier_test learn/classifier_test.cpp seqsync::learn)
target_include_directories(classifier_test PRIVATE ${LIBSVM_INCLUDE_DIR} ${LIBLINEAR_INCLUDE_DIR})
target_link_libraries(classifier_test PRIVATE ${LIBSVM_LIBRARY} ${LIBLINEAR_LIBRARY})
seqsync_test(classifier_registry_test learn/classifier_registry_test.cpp seqsync::execute seqsync::teach)
seqsync_test(progress_test learn/progress_test.cpp seqsync::learn seqsync::teach)
seqsync_test(decision_test learn/decision_test.cpp seqsync::learn)
target_include_directories(decision_test PRIVATE ${LIBSVM_INCLUDE_DIR} ${LIBLINEAR_INCLUDE_DIR})
target_link_libraries(decision_test PRIVATE ${LIBSVM_LIBRARY} ${LIBLINEAR_LIBRARY})
seqsync_test(learner_test learn/learner_test.cpp seqsync::learn seqsync::teach)
seqsync_test(hierarchy_test learn/hierarchy_test.cpp seqsync::learn seqsync::teach)
seqsync_test(graph_dot_test learn/graph_dot_test.cpp seqsync::learn seqsync::teach)
seqsync_test(model_io_test learn/model_io_test.cpp seqsync::learn seqsync::teach)
seqsync_test(executor_test execute/executor_test.cpp seqsync::execute seqsync::teach)
if(SEQSYNC_SANITIZE)
  target_compile_definitions(executor_test PRIVATE SEQSYNC_SANITIZED=1)  # the soak test's 10 s
endif()
seqsync_test(kinematic_teacher_test teach/kinematic_teacher_test.cpp seqsync::teach seqsync::sync)
seqsync_test(cli_test app/cli_test.cpp seqsync::data)
seqsync_test(topic_map_test ros/topic_map_test.cpp seqsync::rosio)
seqsync_test(bag_import_test ros/bag_import_test.cpp seqsync::rosio)
if(SEQSYNC_BUILD_SIM)
  target_compile_definitions(cli_test PRIVATE SEQSYNC_WITH_SIM=1)  # the tests of teach, eval and demo
endif()
# The shipped seqsync keeps the system allocator; only seqsync-bench replaces malloc.
if(SEQSYNC_SANITIZE)
  set(seqsync_sanitized 1)
else()
  set(seqsync_sanitized 0)
endif()
add_test(NAME Cli.SeqsyncDoesNotReplaceMalloc
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/no_malloc_override_test.sh $<TARGET_FILE:seqsync>
    $<TARGET_FILE:seqsync-bench> ${seqsync_sanitized})

add_subdirectory(segment)
if(SEQSYNC_BUILD_SIM)
  add_subdirectory(sim)
  add_subdirectory(eval)
  add_subdirectory(report)
  # The example scene written only as data (examples/lid_placing) end to end through the CLI.
  # Under the sanitizers (several times slower) the same pipeline runs without its eval trials.
  add_test(NAME example_scene
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/example_scene_test.sh $<TARGET_FILE:seqsync>
            ${PROJECT_SOURCE_DIR}/examples/lid_placing ${seqsync_sanitized})
  set_tests_properties(example_scene PROPERTIES LABELS sim TIMEOUT 300)
  # Demonstrations through rosbags (ros teach, import rosbag) against the CSV route, and the bag and
  # map errors. Needs python3-rosbag at run time (skipped without it, unless CI=true).
  add_test(NAME rosbag_import
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/rosbag_test.sh $<TARGET_FILE:seqsync> ${PROJECT_SOURCE_DIR}
            ${seqsync_sanitized})
  set_tests_properties(rosbag_import PROPERTIES LABELS "sim;rosbag" TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

# The installed package works from another project (find_package(seqsync)). Not in the sanitizer
# build: the consumer would link sanitized static libraries without the sanitizer runtime.
if(NOT SEQSYNC_SANITIZE)
add_test(NAME InstallTest.ConsumerProjectBuildsAndRuns
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(InstallTest.ConsumerProjectBuildsAndRuns PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# Evaluation across processes (SEQSYNC_BUILD_MPI): mpirun -n 4 on this machine against one process,
# byte for byte. Not in the sanitizer build (scripts/test.sh builds it without MPI: Open MPI's own
# allocations are reported as leaks, and four sanitized ranks oversubscribe CI's two cores); the
# serialisation and gathering it relies on are tested there by trial_runs_test.
if(SEQSYNC_BUILD_MPI AND SEQSYNC_BUILD_SIM AND NOT SEQSYNC_SANITIZE)
  foreach(what eval sweep errors)
    add_test(NAME Mpi.${what} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/mpi_test.sh $<TARGET_FILE:seqsync>
      ${MPIEXEC_EXECUTABLE} ${what})
    set_tests_properties(Mpi.${what} PROPERTIES LABELS "sim;mpi" TIMEOUT 600 PROCESSORS 2)
  endforeach()
endif()
if(SEQSYNC_BUILD_SIM)
  # The executor as the ROS node runs it (ROS-free: in every build with the simulator).
  seqsync_test(live_executor_test rosnode/live_executor_test.cpp seqsync::live seqsync::teach)
endif()
# The ROS nodes over a private rosmaster (scripts/ros_fixture.sh): label `ros`; not under the
# sanitizers (scripts/test.sh builds that stage without ROS: roscpp's own allocations and threads
# are not the project's to check, and the closed loop would not fit CI's time there).
if(SEQSYNC_BUILD_ROS AND SEQSYNC_BUILD_SIM AND NOT SEQSYNC_SANITIZE)
  foreach(mode decisions joints remap nan stale)
    add_test(NAME RosExecutor.${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/executor_node_test.sh
      $<TARGET_FILE:seqsync> ${PROJECT_SOURCE_DIR} ${mode})
    set_tests_properties(RosExecutor.${mode} PROPERTIES LABELS "ros;sim" TIMEOUT 180)
  endforeach()
  # The launch example through roslaunch, inside a group that remaps the box pose.
  add_test(NAME RosLaunch.Example COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/launch_example_test.sh
    $<TARGET_FILE:seqsync> ${PROJECT_SOURCE_DIR})
  set_tests_properties(RosLaunch.Example PROPERTIES LABELS "ros;sim" TIMEOUT 240)
  add_test(NAME RosNodes.Errors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/node_errors_test.sh $<TARGET_FILE:seqsync>)
  set_tests_properties(RosNodes.Errors PROPERTIES LABELS "ros;sim" TIMEOUT 120)
  # The closed loop from rosbags (ros teach, import rosbag, learn, then ros sim + ros executor on one
  # master) over 3 trials with random start offsets and box positions.
  add_test(NAME RosClosedLoop.ThreeTrials COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/ros_closed_loop.sh
    --trials 3 --seqsync $<TARGET_FILE:seqsync>)
  set_tests_properties(RosClosedLoop.ThreeTrials PROPERTIES LABELS "ros;sim" TIMEOUT 300)
endif()
if(SEQSYNC_BUILD_SIM)
  seqsync_test(sweep_cli_test app/sweep_cli_test.cpp seqsync::data)  # seqsync sweep through the CLI
  if(SEQSYNC_SANITIZE)
    target_compile_definitions(sweep_cli_test PRIVATE SEQSYNC_SANITIZED=1)
  endif()
endif()
