# The navigation core: pure computation, no files, no terminal.
add_library(dkf_core STATIC)
# The headers include each other from this folder ("filter/ekf.hpp"); installed, from include/dkf.
target_include_directories(dkf_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dkf>)
target_link_libraries(dkf_core PUBLIC Eigen3::Eigen dkf_learn fmt::fmt
                               PRIVATE $<BUILD_INTERFACE:dkf_warnings> NLopt::nlopt GeographicLib::GeographicLib)
if(DKF_PCH)
  target_precompile_headers(dkf_core PRIVATE <Eigen/Core> <Eigen/Geometry> <Eigen/Cholesky> <fmt/format.h>
                            <algorithm> <cmath> <filesystem> <functional> <memory> <optional> <string> <vector>)
endif()
foreach(layer geodesy ins filter motion eval sim pipeline dkf studies)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/sources.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${layer}/sources.cmake)
  endif()
endforeach()
