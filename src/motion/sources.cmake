target_sources(dkf_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/motion_head.cpp
  ${CMAKE_CURRENT_LIST_DIR}/motion_data.cpp
  ${CMAKE_CURRENT_LIST_DIR}/motion_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/learned_source.cpp
  ${CMAKE_CURRENT_LIST_DIR}/speed_features.cpp
  ${CMAKE_CURRENT_LIST_DIR}/adaptive_source.cpp
  ${CMAKE_CURRENT_LIST_DIR}/motion_training.cpp)
