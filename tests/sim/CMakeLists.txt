# Tests of the simulation stage, one program per source file of src/sim (and app/cmd_teach.cpp).
# Under the sanitizers (3-5x slower) the statistical tests run fewer seeded trials
# (SEQSYNC_SIM_SANITIZED); the Release build runs the issue's numbers.
include(${PROJECT_SOURCE_DIR}/src/sim/mujoco.cmake)

seqsync_test(sim_scene_test scene_test.cpp seqsync::sim mujoco::mujoco)
seqsync_test(sim_primitive_test primitive_test.cpp seqsync::sim)
seqsync_test(sim_controller_test controller_test.cpp seqsync::sim)
seqsync_test(sim_outcome_test outcome_test.cpp seqsync::sim mujoco::mujoco)
seqsync_test(sim_condition_test condition_test.cpp seqsync::sim)
seqsync_test(sim_simulation_test simulation_test.cpp seqsync::sim mujoco::mujoco)
seqsync_test(sim_teacher_test teacher_test.cpp seqsync::sim seqsync::sync)
seqsync_test(sim_tray_test tray_test.cpp seqsync::sim)
seqsync_test(sim_cmd_teach_test cmd_teach_test.cpp seqsync::data nlohmann_json::nlohmann_json)
seqsync_test(render_test render_test.cpp seqsync::sim)
seqsync_test(sim_scene_bag_test scene_bag_test.cpp seqsync::sim mujoco::mujoco)

foreach(t sim_scene_test sim_primitive_test sim_controller_test sim_outcome_test sim_simulation_test sim_teacher_test
          sim_tray_test sim_cmd_teach_test sim_scene_bag_test)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE SEQSYNC_MODELS_SOURCE_DIR="${PROJECT_SOURCE_DIR}/models")
    if(SEQSYNC_SANITIZE)
      target_compile_definitions(${t} PRIVATE SEQSYNC_SIM_SANITIZED=1)
    endif()
  endif()
endforeach()
