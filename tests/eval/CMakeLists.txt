# Tests of the evaluation stage (closed loop with the simulator).
seqsync_test(ground_truth_test ground_truth_test.cpp seqsync::eval)
seqsync_test(reproduce_test reproduce_test.cpp seqsync::eval)
seqsync_test(evaluate_test evaluate_test.cpp seqsync::eval)
seqsync_test(activation_chart_test activation_chart_test.cpp seqsync::eval)
# The statistical trial counts are for the plain build; under the sanitizers a few trials suffice.
foreach(t reproduce_test evaluate_test)
  if(SEQSYNC_SANITIZE)
    target_compile_definitions(${t} PRIVATE SEQSYNC_SANITIZED=1)
  endif()
endforeach()
# The 3D replay's export against MuJoCo's own data (needs MuJoCo's headers for the cross-checks).
include(${PROJECT_SOURCE_DIR}/src/sim/mujoco.cmake)
seqsync_test(view_test view_test.cpp seqsync::eval mujoco::mujoco)
