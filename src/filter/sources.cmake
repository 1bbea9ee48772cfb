target_sources(dkf_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/system_model.cpp ${CMAKE_CURRENT_LIST_DIR}/ekf.cpp)
