# Installation (docs/install.md): `cmake --install <build> --prefix <prefix>` puts
#   bin/dkf                          the command-line program
#   share/dkf/plot_results.py        the script of `dkf plot`
#   share/dkf/models/                the shipped motion models and their cards (motion: model: NAME)
#   include/dkf/<layer>/*.hpp        the library headers (they include each other as "filter/ekf.hpp",
#                                    so include/dkf is the include folder)
#   lib/libdkf_{learn,core,io,app}.a the library layers
#   lib/cmake/dkf/                   the package configuration: find_package(dkf CONFIG), dkf::dkf
# The internal targets (dkf_warnings, the precompiled headers, the tests) are not installed.
# Components: `cli` (bin, share: what the Python package bundles, setup.py), `dev` (headers,
# libraries, package configuration) and `python` (the extension module; not part of a plain install,
# EXCLUDE_FROM_ALL: it belongs in a Python environment, see setup.py).
include(CMakePackageConfigHelpers)

# dkf::dkf: the whole library. An interface target of its own (the name dkf is the program's).
add_library(dkf_lib INTERFACE)
target_link_libraries(dkf_lib INTERFACE dkf_app dkf_io dkf_core dkf_learn)
set_target_properties(dkf_lib PROPERTIES EXPORT_NAME dkf)
set_target_properties(dkf_learn PROPERTIES EXPORT_NAME learn)
set_target_properties(dkf_core PROPERTIES EXPORT_NAME core)
set_target_properties(dkf_io PROPERTIES EXPORT_NAME io)
set_target_properties(dkf_app PROPERTIES EXPORT_NAME app)
# The same names in the build tree, for a project that adds dkf with add_subdirectory().
add_library(dkf::dkf ALIAS dkf_lib)
add_library(dkf::learn ALIAS dkf_learn)
add_library(dkf::core ALIAS dkf_core)
add_library(dkf::io ALIAS dkf_io)
add_library(dkf::app ALIAS dkf_app)

set(DKF_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dkf)
install(TARGETS dkf_lib dkf_app dkf_io dkf_core dkf_learn EXPORT dkfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dkf COMPONENT dev
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN cli EXCLUDE)
install(EXPORT dkfTargets NAMESPACE dkf:: DESTINATION ${DKF_INSTALL_CMAKEDIR} COMPONENT dev)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dkfConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dkfConfig.cmake
                              INSTALL_DESTINATION ${DKF_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the interface, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dkfConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dkfConfig.cmake ${PROJECT_BINARY_DIR}/dkfConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/dkfGeographicLibTarget.cmake
        DESTINATION ${DKF_INSTALL_CMAKEDIR} COMPONENT dev)

install(TARGETS dkf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
install(FILES ${DKF_PLOT_SCRIPT_SOURCE} DESTINATION ${CMAKE_INSTALL_DATADIR}/dkf COMPONENT cli)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dkf/models
        COMPONENT cli FILES_MATCHING PATTERN "*.dkfm" PATTERN "*.md")

if(DKF_BUILD_PYTHON)
  # Into the root of the prefix given: setup.py installs it from there into site-packages.
  install(TARGETS dkf_python LIBRARY DESTINATION . COMPONENT python EXCLUDE_FROM_ALL)
endif()
