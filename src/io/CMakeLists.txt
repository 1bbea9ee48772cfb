# Readers and writers around the core: data files, configuration, results.
add_library(dkf_io STATIC)
target_include_directories(dkf_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dkf_io PUBLIC dkf_core yaml-cpp nlohmann_json::nlohmann_json fmt::fmt PRIVATE dkf_warnings)
file(GLOB DKF_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(dkf_io PRIVATE ${DKF_IO_SOURCES})
