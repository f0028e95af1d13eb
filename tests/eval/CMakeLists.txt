# Tests of the evaluation stage (closed loop with the simulator).
seqsync_test(ground_truth_test ground_truth_test.cpp seqsync::eval)
seqsync_test(reproduce_test reproduce_test.cpp seqsync::eval)
seqsync_test(evaluate_test evaluate_test.cpp seqsync::eval)
seqsync_test(activation_chart_test activation_chart_test.cpp seqsync::eval)
# The work items of evaluation across processes (serialisation, gathering; the sweep's cells).
seqsync_test(trial_runs_test trial_runs_test.cpp seqsync::eval)
# The statistical trial counts are for the plain build; under the sanitizers a few trials suffice.
foreach(t reproduce_test evaluate_test trial_runs_test)
  if(SEQSYNC_SANITIZE)
    target_compile_definitions(${t} PRIVATE SEQSYNC_SANITIZED=1)
  endif()
endforeach()
seqsync_test(trajectory_chart_test trajectory_chart_test.cpp seqsync::eval)
seqsync_test(sync_histogram_test sync_histogram_test.cpp seqsync::eval)
seqsync_test(result_columns_test result_columns_test.cpp seqsync::eval)
# The report of a small in-process demo (one scene, 4 demonstrations, 2 trials, 2 approaches; 5 s):
# its tests share the one demo, so the program runs as one test (gtest_discover_tests would run the
# demo once per test), with seqsync_test's settings.
add_executable(report_test report_test.cpp)
target_link_libraries(report_test PRIVATE seqsync::eval GTest::gtest GTest::gtest_main seqsync_warnings)
target_compile_definitions(report_test PRIVATE SEQSYNC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SEQSYNC_CLI="$<TARGET_FILE:seqsync>")
if(SEQSYNC_SANITIZE)
  target_compile_options(report_test PRIVATE -O0)
endif()
add_test(NAME ReportTest.SmallDemoReport COMMAND report_test)
set_tests_properties(ReportTest.SmallDemoReport PROPERTIES TIMEOUT 300
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sim/lsan.supp")
# The 3D replay's export against MuJoCo's own data (needs MuJoCo's headers for the cross-checks).
include(${PROJECT_SOURCE_DIR}/src/sim/mujoco.cmake)
seqsync_test(view_test view_test.cpp seqsync::eval mujoco::mujoco)
