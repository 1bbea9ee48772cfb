# Readers and writers around the core, one subfolder per kind (a format's reader sits beside its
# writer). The configurations that name the engine's options are the application's (src/app/config).
#   common/   text, CSV and YAML primitives, number formatting, atomic files and folders
#   formats/  sensor data sets: KITTI, RTKLIB, KF-GINS, dkf CSV, generic CSV IMU, the record stream
#   results/  the results folder: per-epoch rows, the writer and its reader, GIS tracks, reports
#   model/    model files (sequence models, motion models)
add_library(dkf_io STATIC)
target_include_directories(dkf_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dkf>)
target_link_libraries(dkf_io PUBLIC dkf_core yaml-cpp nlohmann_json::nlohmann_json fmt::fmt
                             PRIVATE $<BUILD_INTERFACE:dkf_warnings>)
file(GLOB DKF_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
target_sources(dkf_io PRIVATE ${DKF_IO_SOURCES})
# Where the shipped motion models are (io/model/shipped_models.hpp): the source tree's models/, and
# share/dkf/models relative to an installed program's bin/ (cmake/dkfInstall.cmake installs them).
file(RELATIVE_PATH DKF_MODELS_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/dkf/models)
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/model/shipped_models.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             DKF_MODELS_SOURCE_DIR="${PROJECT_SOURCE_DIR}/models" DKF_MODELS_FROM_BINDIR="${DKF_MODELS_FROM_BINDIR}")
# What nearly every reader and writer includes, parsed once (its own header: dkf_core's is built
# with other definitions and, as every library here, -fPIC, so it cannot be shared).
if(DKF_PCH)
  target_precompile_headers(dkf_io PRIVATE <Eigen/Core> <Eigen/Geometry> <fmt/format.h> <algorithm>
                            <cmath> <filesystem> <optional> <string> <string_view> <vector>)
endif()
if(DKF_UNITY_IO)
  set_target_properties(dkf_io PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
