# Tests of the Segmenter stage, one program per source file of src/segment (and app/cmd_segment*.cpp,
# app/cmd_import.cpp run as the CLI).
seqsync_test(segment_cut_candidates_test cut_candidates_test.cpp seqsync::segment)
seqsync_test(segment_hmm_test hmm_test.cpp seqsync::segment)
seqsync_test(segment_goal_hmm_test goal_hmm_test.cpp seqsync::segment)
seqsync_test(segment_segmenter_test segmenter_test.cpp seqsync::segment seqsync::teach)
seqsync_test(segment_sync_pass_test sync_pass_test.cpp seqsync::segment nlohmann_json::nlohmann_json)
seqsync_test(segment_matching_test matching_test.cpp seqsync::segment)
seqsync_test(segment_score_test score_test.cpp seqsync::segment)
seqsync_test(segment_qualisys_test qualisys_test.cpp seqsync::segment)
# Writes its HDF5 files with libhdf5's C API (found by src/segment/CMakeLists.txt).
seqsync_test(segment_hdf5_import_test hdf5_import_test.cpp seqsync::hdf5 ${HDF5_SERIAL_LIBRARY})
target_include_directories(segment_hdf5_import_test PRIVATE ${HDF5_SERIAL_INCLUDE_DIR})
# Acceptance on the real recordings in ../shared/data (skipped when absent, failing when CI=true).
seqsync_test(segment_real_data_test real_data_test.cpp seqsync::segment)
# The subcommands, run as the CLI.
seqsync_test(segment_cmd_segment_test cmd_segment_test.cpp nlohmann_json::nlohmann_json)
seqsync_test(segment_cmd_segment_score_test cmd_segment_score_test.cpp nlohmann_json::nlohmann_json)
seqsync_test(segment_cmd_import_test cmd_import_test.cpp)
# Acceptance on the MuJoCo teacher's sets, when the simulation stage is built.
if(TARGET seqsync::sim)
  seqsync_test(segment_teach_acceptance_test teach_acceptance_test.cpp seqsync::segment seqsync::sim)
  if(SEQSYNC_SANITIZE)
    target_compile_definitions(segment_teach_acceptance_test PRIVATE SEQSYNC_SEGMENT_SANITIZED=1)
  endif()
endif()
