# Segmenter stage (issue 4): library seqsync_segment (cut candidates, goal HMM, scoring, import of
# real recordings) and its subcommands segment, segment-score and import.
seqsync_add_stage(segment
  SOURCES cut_candidates.cpp hmm.cpp goal_hmm.cpp segmenter.cpp sync_pass.cpp matching.cpp score.cpp qualisys.cpp
  DEPS seqsync::sync)

if(TARGET seqsync)
  target_sources(seqsync PRIVATE
    ${PROJECT_SOURCE_DIR}/app/cmd_segment.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_segment_score.cpp
    ${PROJECT_SOURCE_DIR}/app/cmd_import.cpp)
  target_link_libraries(seqsync PRIVATE seqsync::segment)
endif()
