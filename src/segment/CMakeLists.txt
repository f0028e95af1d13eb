# Segmenter stage (issue 4): library seqsync_segment (cut candidates, goal HMM, scoring, import of
# real recordings) and its subcommands segment, segment-score and import.
# HDF5 episodes (import hdf5) are read with Debian's libhdf5 C API (libhdf5-dev, serial flavour).
# Found as libsvm is, not with FindHDF5: that module needs the C language enabled, in this project
# and in every project that links the installed (static) seqsync::segment.
find_path(HDF5_SERIAL_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial REQUIRED)
find_library(HDF5_SERIAL_LIBRARY NAMES hdf5_serial hdf5 PATH_SUFFIXES hdf5/serial REQUIRED)
seqsync_add_stage(segment
  SOURCES cut_candidates.cpp hmm.cpp goal_hmm.cpp segmenter.cpp sync_pass.cpp matching.cpp score.cpp qualisys.cpp
  DEPS seqsync::sync)
# The HDF5 import in a library of its own: only what imports HDF5 episodes loads libhdf5 (and its
# curl, Kerberos, ... : about 12 ms of every process's start): seqsync-hdf5, not seqsync.
seqsync_add_stage(hdf5 SOURCES hdf5_import.cpp DEPS seqsync::data PRIVATE_DEPS ${HDF5_SERIAL_LIBRARY})
target_include_directories(seqsync_hdf5 PRIVATE ${HDF5_SERIAL_INCLUDE_DIR})

if(TARGET seqsync)
  target_sources(seqsync PRIVATE
    ${PROJECT_SOURCE_DIR}/app/cmd_segment.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_segment_score.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_import.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_import_hdf5.cpp)
  target_link_libraries(seqsync PRIVATE seqsync::segment)
  # seqsync import hdf5 parses its options and runs seqsync-hdf5 (app/import_hdf5.hpp).
  add_executable(seqsync-hdf5 ${PROJECT_SOURCE_DIR}/app/hdf5_main.cpp ${PROJECT_SOURCE_DIR}/app/cmd_import_hdf5.cpp
    ${PROJECT_SOURCE_DIR}/app/cli_common.cpp)
  target_link_libraries(seqsync-hdf5 PRIVATE seqsync::hdf5 seqsync::segment seqsync::execute seqsync::teach
    CLI11::CLI11 nlohmann_json::nlohmann_json seqsync_warnings)
  add_dependencies(seqsync seqsync-hdf5)
  install(TARGETS seqsync-hdf5 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
