target_sources(dkf_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/features.cpp
  ${CMAKE_CURRENT_LIST_DIR}/learned_step.cpp
  ${CMAKE_CURRENT_LIST_DIR}/training.cpp
  ${CMAKE_CURRENT_LIST_DIR}/training_data.cpp
  ${CMAKE_CURRENT_LIST_DIR}/deep_job.cpp)
