target_sources(dkf_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/system_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ekf.cpp
  ${CMAKE_CURRENT_LIST_DIR}/time_screen.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vehicle_measurement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/heading_measurement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/filter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/rts_smoother.cpp)
