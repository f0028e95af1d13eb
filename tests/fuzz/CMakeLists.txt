# libFuzzer harnesses for seqsync's input parsers: demonstration CSV, task.json, model files,
# goals.json and VMCI segmentations, Qualisys TSV exports, scene files, topic maps and rosbag imports, and whole demonstration-set
# folders through the synchronisation analysis, the executor replaying accepted models, and the CLI's per-flow option values.
#
# A standalone project, separate from the main build: libFuzzer needs clang, and clang 14 cannot
# compile libstdc++ 12's <ranges>, so everything here is built with clang 14 against libc++ 14.
# The parser sources are compiled directly from ../../src. Usually driven by scripts/run_fuzzers.sh:
#
#   CXX=clang++-14 cmake -S tests/fuzz -B build-fuzz && cmake --build build-fuzz -j2
#   build-fuzz/fuzz_csv -max_total_time=30 build-fuzz/corpus/fuzz_csv
cmake_minimum_required(VERSION 3.25)
project(seqsync_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "The fuzzers need clang (libFuzzer); configure with CXX=clang++-14 "
                      "(found ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}).")
endif()
if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 14)
  message(FATAL_ERROR "The fuzzers need clang >= 14 (found ${CMAKE_CXX_COMPILER_VERSION}).")
endif()

set(SEQSYNC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
cmake_path(NORMAL_PATH SEQSYNC_ROOT)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No build type: the flags below are the whole story. Assertions stay on (no NDEBUG), so Eigen's
# bounds checks and seqsync's own asserts are part of what the fuzzers check.
set(CMAKE_BUILD_TYPE "" CACHE STRING "Unused: the fuzz build sets its own flags" FORCE)

# The main project's version, for seqsync/version.hpp.
file(READ ${SEQSYNC_ROOT}/CMakeLists.txt SEQSYNC_TOP_CMAKE)
if(NOT SEQSYNC_TOP_CMAKE MATCHES "project\\([ \t\r\n]*seqsync[ \t\r\n]+VERSION[ \t\r\n]+([0-9]+\\.[0-9]+\\.[0-9]+)")
  message(FATAL_ERROR "Cannot read the version from ${SEQSYNC_ROOT}/CMakeLists.txt (project(seqsync VERSION x.y.z ...))")
endif()
set(PROJECT_VERSION ${CMAKE_MATCH_1})
configure_file(${SEQSYNC_ROOT}/cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/seqsync/version.hpp @ONLY)
message(STATUS "seqsync_fuzz: seqsync version ${PROJECT_VERSION}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
find_path(LIBLINEAR_INCLUDE_DIR linear.h REQUIRED)
find_library(LIBLINEAR_LIBRARY linear REQUIRED)

set(SEQSYNC_FUZZ_COMMON_FLAGS -stdlib=libc++ -g -O1 -fno-omit-frame-pointer)
# Every UBSan finding aborts, so libFuzzer records it as a crash.
set(SEQSYNC_FUZZ_SANITIZERS address,undefined)
add_compile_options(${SEQSYNC_FUZZ_COMMON_FLAGS} -fno-sanitize-recover=all)
add_link_options(-stdlib=libc++)

# The code under test, instrumented for coverage (fuzzer-no-link) and the sanitizers.
# model_io.cpp needs check(ClassifierConfig) from classifier.cpp (hence libsvm/liblinear, C
# libraries that link fine with libc++) and check(SyncConfig) from sync_points.cpp (which in turn
# uses the sequence graph). decision.cpp evaluates parsed classifiers in fuzz_model. qualisys.cpp
# (Qualisys TSV and VMCI segmentation readers; depends on the data layer only) is for fuzz_tsv and
# fuzz_goals.
file(GLOB SEQSYNC_DATA_SOURCES CONFIGURE_DEPENDS ${SEQSYNC_ROOT}/src/data/*.cpp)
# The classifier rows (model_io reads and writes every classifier through its row).
file(GLOB SEQSYNC_CLASSIFIER_SOURCES CONFIGURE_DEPENDS ${SEQSYNC_ROOT}/src/learn/classifiers/*.cpp)
add_library(seqsync_fuzz_core STATIC
  ${SEQSYNC_DATA_SOURCES}
  ${SEQSYNC_ROOT}/src/learn/model_io.cpp
  ${SEQSYNC_ROOT}/src/learn/skill_model.cpp
  ${SEQSYNC_ROOT}/src/learn/classifier.cpp
  ${SEQSYNC_ROOT}/src/learn/classifier_registry.cpp
  ${SEQSYNC_CLASSIFIER_SOURCES}
  ${SEQSYNC_ROOT}/src/learn/decision.cpp
  ${SEQSYNC_ROOT}/src/learn/learner.cpp
  ${SEQSYNC_ROOT}/src/learn/hierarchy.cpp
  ${SEQSYNC_ROOT}/src/execute/executor.cpp
  ${SEQSYNC_ROOT}/src/sync/sync_points.cpp
  ${SEQSYNC_ROOT}/src/sync/order_constraints.cpp
  ${SEQSYNC_ROOT}/src/sync/sync_json.cpp
  ${SEQSYNC_ROOT}/src/sequence/sequence_graph.cpp
  ${SEQSYNC_ROOT}/src/segment/qualisys.cpp
  ${SEQSYNC_ROOT}/src/segment/cut_candidates.cpp
  ${SEQSYNC_ROOT}/src/segment/hmm.cpp
  ${SEQSYNC_ROOT}/src/segment/goal_hmm.cpp
  ${SEQSYNC_ROOT}/src/segment/segmenter.cpp
  ${SEQSYNC_ROOT}/src/segment/sync_pass.cpp
  ${SEQSYNC_ROOT}/src/segment/matching.cpp
  ${SEQSYNC_ROOT}/src/segment/score.cpp
  ${SEQSYNC_ROOT}/src/sim/scene_file.cpp
  ${SEQSYNC_ROOT}/src/ros/topic_map.cpp
  ${SEQSYNC_ROOT}/src/ros/bag.cpp
  ${SEQSYNC_ROOT}/src/ros/bag_import.cpp)
# bag.cpp looks for the bag script in the source tree (fuzz_topic_map never runs it).
target_compile_definitions(seqsync_fuzz_core PRIVATE
  SEQSYNC_ROSBAG_SOURCE_SCRIPT="${SEQSYNC_ROOT}/python/ros/seqsync_rosbag.py")
target_include_directories(seqsync_fuzz_core PUBLIC ${SEQSYNC_ROOT}/include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(seqsync_fuzz_core PRIVATE ${LIBSVM_INCLUDE_DIR} ${LIBLINEAR_INCLUDE_DIR})
target_compile_options(seqsync_fuzz_core PRIVATE -fsanitize=fuzzer-no-link,${SEQSYNC_FUZZ_SANITIZERS})
target_link_libraries(seqsync_fuzz_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  ${LIBSVM_LIBRARY} ${LIBLINEAR_LIBRARY})

# One executable per harness: fuzz_NAME.cpp defines LLVMFuzzerTestOneInput; its seed corpus is
# corpus/fuzz_NAME/ (scripts/run_fuzzers.sh runs them all).
set(SEQSYNC_FUZZERS fuzz_csv fuzz_task_json fuzz_model fuzz_goals fuzz_tsv fuzz_scene fuzz_demo_set fuzz_replay fuzz_options
  fuzz_import fuzz_topic_map)
foreach(harness IN LISTS SEQSYNC_FUZZERS)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE seqsync_fuzz_core)
  target_compile_options(${harness} PRIVATE -fsanitize=fuzzer,${SEQSYNC_FUZZ_SANITIZERS} -Wall -Wextra)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer,${SEQSYNC_FUZZ_SANITIZERS})
  # Debian's libclang_rt.fuzzer (and libsvm/liblinear, C APIs implemented in C++) are built
  # against libstdc++; only C interfaces cross between them and the libc++ code under test.
  # (clang rewrites -lstdc++ to -lc++ under -stdlib=libc++, hence the -l: form.)
  target_link_libraries(${harness} PRIVATE -l:libstdc++.so.6)
endforeach()
# fuzz_scene reads its input as models/box.json (relative robot paths resolve there).
target_compile_definitions(fuzz_scene PRIVATE SEQSYNC_FUZZ_MODELS_DIR="${SEQSYNC_ROOT}/models")
