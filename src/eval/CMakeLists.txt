# Evaluation stage (needs the simulator): closed-loop reproduction, ground-truth judging, the
# evaluation harness, activation charts; subcommands reproduce, eval and demo.
# mujoco::mujoco is imported per directory: find it here too.
include(${PROJECT_SOURCE_DIR}/src/sim/mujoco.cmake)

# The 3D replay (view.cpp) inlines three.js, pinned in web/package.json and installed by
# scripts/install_deps.sh (npm ci --prefix web); when it is missing, configuring runs npm ci once.
set(SEQSYNC_THREE_JS "${PROJECT_SOURCE_DIR}/web/node_modules/three/build/three.module.min.js" CACHE FILEPATH
  "three.js's ES module build, inlined into the pages of seqsync view")
if(NOT EXISTS "${SEQSYNC_THREE_JS}")
  find_program(SEQSYNC_NPM npm)
  if(SEQSYNC_NPM)
    message(STATUS "seqsync: installing three.js (npm ci --prefix ${PROJECT_SOURCE_DIR}/web)")
    execute_process(COMMAND ${SEQSYNC_NPM} ci --ignore-scripts --no-audit --no-fund --prefix ${PROJECT_SOURCE_DIR}/web
      RESULT_VARIABLE _seqsync_npm_rc)
  endif()
  if(NOT EXISTS "${SEQSYNC_THREE_JS}")
    message(FATAL_ERROR "seqsync: ${SEQSYNC_THREE_JS} is missing: run scripts/install_deps.sh (it installs npm and "
                        "runs npm ci --prefix web), or set SEQSYNC_THREE_JS to three.module.min.js")
  endif()
endif()
set(_seqsync_js_out ${CMAKE_BINARY_DIR}/generated/seqsync_js)
add_custom_command(OUTPUT ${_seqsync_js_out}/three_js.cpp
  COMMAND ${CMAKE_COMMAND} -DINPUT=${SEQSYNC_THREE_JS} -DOUTPUT=${_seqsync_js_out}/three_js.cpp -DVARIABLE=kThreeJs
          -DES_MODULE=ON -P ${PROJECT_SOURCE_DIR}/cmake/embed_js.cmake
  DEPENDS ${SEQSYNC_THREE_JS} ${PROJECT_SOURCE_DIR}/cmake/embed_js.cmake
  COMMENT "Embedding three.js" VERBATIM)
add_custom_command(OUTPUT ${_seqsync_js_out}/view_player_js.cpp
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/view_player.js
          -DOUTPUT=${_seqsync_js_out}/view_player_js.cpp -DVARIABLE=kViewPlayerJs -P ${PROJECT_SOURCE_DIR}/cmake/embed_js.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/view_player.js ${PROJECT_SOURCE_DIR}/cmake/embed_js.cmake
  COMMENT "Embedding the replay player" VERBATIM)

seqsync_add_stage(eval
  SOURCES ground_truth.cpp reproduce.cpp evaluate.cpp activation_chart.cpp trajectory_chart.cpp sync_histogram.cpp switch_score_chart.cpp result_columns.cpp report.cpp results_json.cpp demo.cpp run_folder.cpp sweep.cpp
    view.cpp ${_seqsync_js_out}/three_js.cpp ${_seqsync_js_out}/view_player_js.cpp
  DEPS seqsync::sim seqsync::segment nlohmann_json::nlohmann_json
  PRIVATE_DEPS mujoco::mujoco)

if(TARGET seqsync)
  target_sources(seqsync PRIVATE ${PROJECT_SOURCE_DIR}/app/cmd_reproduce.cpp ${PROJECT_SOURCE_DIR}/app/cmd_eval.cpp ${PROJECT_SOURCE_DIR}/app/cmd_demo.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_sweep.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_view.cpp)
  target_link_libraries(seqsync PRIVATE seqsync::eval)
endif()
