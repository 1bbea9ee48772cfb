target_sources(dkf_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/wgs84.cpp)
