# The pipeline: records from a source (io/formats/record_source.hpp), through the one preparation
# stage (prepare/: the streamed stage, gyro lag, mounting, clock offset, alignment, GNSS faults),
# into the filter, and out to the sinks (results folder, rows, memory, the outage study's branches).
target_sources(dkf_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/prepare/preparation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/track_aligner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/whole_dataset.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/gnss_faults.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/time_alignment.cpp
  ${CMAKE_CURRENT_LIST_DIR}/run.cpp
  ${CMAKE_CURRENT_LIST_DIR}/job.cpp
  ${CMAKE_CURRENT_LIST_DIR}/replay_filter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/live_run.cpp
)
