target_sources(dkf_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/reference_track.cpp
  ${CMAKE_CURRENT_LIST_DIR}/outage_study.cpp
  ${CMAKE_CURRENT_LIST_DIR}/allan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/odometry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/odometry_stream.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reference_window.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dataset_window.cpp
  ${CMAKE_CURRENT_LIST_DIR}/filter_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reference_motion.cpp
)
