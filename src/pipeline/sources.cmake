# The pipeline: records from a source, through the one preparation stage, into the filter, and out
# to the sinks (results folder, rows, memory, the outage study's branches).
target_sources(dkf_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/preparation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/run.cpp
  ${CMAKE_CURRENT_LIST_DIR}/job.cpp
  ${CMAKE_CURRENT_LIST_DIR}/replay_filter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/track_aligner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/live_run.cpp
)
