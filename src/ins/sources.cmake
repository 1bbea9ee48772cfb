target_sources(dkf_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/increments.cpp
  ${CMAKE_CURRENT_LIST_DIR}/strapdown.cpp
  ${CMAKE_CURRENT_LIST_DIR}/alignment.cpp)
