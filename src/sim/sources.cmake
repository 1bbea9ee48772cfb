target_sources(dkf_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/kinematic_truth.cpp)
