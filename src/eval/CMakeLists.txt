# Evaluation stage (needs the simulator): closed-loop reproduction, ground-truth judging, the
# evaluation harness, activation charts; subcommands reproduce, eval and demo.
# mujoco::mujoco is imported per directory: find it here too.
include(${PROJECT_SOURCE_DIR}/src/sim/mujoco.cmake)

seqsync_add_stage(eval
  SOURCES ground_truth.cpp reproduce.cpp evaluate.cpp activation_chart.cpp trajectory_chart.cpp sync_histogram.cpp switch_score_chart.cpp result_columns.cpp report.cpp results_json.cpp demo.cpp run_folder.cpp sweep.cpp
  DEPS seqsync::sim seqsync::segment nlohmann_json::nlohmann_json
  PRIVATE_DEPS mujoco::mujoco)

if(TARGET seqsync)
  target_sources(seqsync PRIVATE ${PROJECT_SOURCE_DIR}/app/cmd_reproduce.cpp ${PROJECT_SOURCE_DIR}/app/cmd_eval.cpp ${PROJECT_SOURCE_DIR}/app/cmd_demo.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_sweep.cpp)
  target_link_libraries(seqsync PRIVATE seqsync::eval)
endif()
