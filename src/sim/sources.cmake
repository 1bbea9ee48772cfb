target_sources(dkf_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/kinematic_truth.cpp
  ${CMAKE_CURRENT_LIST_DIR}/motion_profile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/imu_errors.cpp
  ${CMAKE_CURRENT_LIST_DIR}/thermal_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gnss_sim.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulate.cpp
)
