# Segmenter stage (issue 4): library seqsync_segment (cut candidates, goal HMM, scoring, import of
# real recordings) and its subcommands segment, segment-score and import.
# HDF5 episodes (import hdf5) are read with Debian's libhdf5 C API (libhdf5-dev, serial flavour).
# Found as libsvm is, not with FindHDF5: that module needs the C language enabled, in this project
# and in every project that links the installed (static) seqsync::segment.
find_path(HDF5_SERIAL_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial REQUIRED)
find_library(HDF5_SERIAL_LIBRARY NAMES hdf5_serial hdf5 PATH_SUFFIXES hdf5/serial REQUIRED)
seqsync_add_stage(segment
  SOURCES cut_candidates.cpp hmm.cpp goal_hmm.cpp segmenter.cpp sync_pass.cpp matching.cpp score.cpp qualisys.cpp
          hdf5_import.cpp
  DEPS seqsync::sync PRIVATE_DEPS ${HDF5_SERIAL_LIBRARY})
target_include_directories(seqsync_segment PRIVATE ${HDF5_SERIAL_INCLUDE_DIR})

if(TARGET seqsync)
  target_sources(seqsync PRIVATE
    ${PROJECT_SOURCE_DIR}/app/cmd_segment.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_segment_score.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_import.cpp)
  target_link_libraries(seqsync PRIVATE seqsync::segment)
endif()
