# The application above the library: what the command-line program and the Python module share.
#   config/   the YAML configurations (run, deep, data.format files, simulation profiles): they
#             name the engine's option structs (pipeline, filter, motion, deep filter, simulator),
#             so they sit above both the engine and the readers, not among the readers in io/
#   data/     a data set read and prepared as a whole, or the streaming opener for it
#   motion/   the learned motion measurements from a model file, for dkf ekf / run and Python
add_library(dkf_app STATIC)
target_include_directories(dkf_app PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dkf>)
target_link_libraries(dkf_app PUBLIC dkf_io dkf_core yaml-cpp fmt::fmt PRIVATE $<BUILD_INTERFACE:dkf_warnings>)
file(GLOB DKF_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
target_sources(dkf_app PRIVATE ${DKF_APP_SOURCES})
if(DKF_PCH)
  target_precompile_headers(dkf_app PRIVATE <Eigen/Core> <fmt/format.h> <yaml-cpp/yaml.h> <algorithm>
                            <cmath> <filesystem> <optional> <string> <vector>)
endif()
# With dkf_io's unity build: these files were part of it and keep its batches' rules.
if(DKF_UNITY_IO)
  set_target_properties(dkf_app PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
