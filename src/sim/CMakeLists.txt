# Simulation stage (issue 3): library seqsync_sim (MuJoCo scenes, MPs, task-space control, simulated
# teachers) and its subcommand `teach`. MuJoCo is a private dependency: nothing outside this stage
# includes its headers, so the learning core builds and runs without it.
include(${CMAKE_CURRENT_LIST_DIR}/mujoco.cmake)
# Off-screen pictures (render.cpp): software OpenGL (OSMesa) and libpng. libpng is linked by full
# path, so the installed package needs no find module for it; libOSMesa is only compiled against
# and opened at the first picture (dlopen: linked, it cost every seqsync process 35 ms at start).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED osmesa)
find_package(PNG REQUIRED)

seqsync_add_stage(sim
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/condition.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/scene_file.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/scene.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/primitive.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/controller.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/outcome.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/simulation.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/bare_physics.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/teacher.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/render.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/scene_topic_map.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/scene_bag.cpp
  DEPS seqsync::execute seqsync::rosio
  PRIVATE_DEPS mujoco::mujoco ${CMAKE_DL_LIBS} ${PNG_LIBRARIES})
target_include_directories(seqsync_sim PRIVATE ${OSMESA_INCLUDE_DIRS} ${PNG_INCLUDE_DIRS})
# Build-tree lookup of the scenes; installed ones are found relative to the executable.
target_compile_definitions(seqsync_sim PRIVATE SEQSYNC_MODELS_SOURCE_DIR="${PROJECT_SOURCE_DIR}/models")

install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/seqsync/models
  FILES_MATCHING PATTERN "*.xml" PATTERN "*.json" PATTERN "*.urdf")

if(TARGET seqsync)
  target_sources(seqsync PRIVATE ${PROJECT_SOURCE_DIR}/app/cmd_teach.cpp ${PROJECT_SOURCE_DIR}/app/cmd_ros_teach.cpp)
  target_link_libraries(seqsync PRIVATE seqsync::sim)
  target_compile_definitions(seqsync PRIVATE SEQSYNC_WITH_SIM=1)
endif()
