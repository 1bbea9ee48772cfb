# The command-line program. Each subcommand lives in its own cmd_<name>.cpp, its file-local names in
# a namespace named after the file (cmd_<name>), so that the files can share a translation unit.
file(GLOB DKF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dkf ${DKF_CLI_SOURCES})
target_link_libraries(dkf PRIVATE dkf_app CLI11::CLI11 fmt::fmt dkf_warnings)
set_target_properties(dkf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# A unity build (DKF_UNITY_FRONTENDS, default ON): CLI11 is header-only (Debian's 2.1 has no compiled
# mode), so every file that registers a command compiled CLI11's App and Option code again, about
# 12 s of CPU per file; two translation units compile it twice instead of 17 times.
if(DKF_UNITY_FRONTENDS)
  set_target_properties(dkf PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 9)
endif()
# What the program is told at build time (cli/build_info.hpp): its version (the project's, one
# source for the CLI, the Python module and setup.py) and where `dkf plot` finds its script and
# Python. The script is installed to share/dkf (cmake/dkfInstall.cmake); the program looks for it
# there relative to its own folder (so an installed tree can be moved, and a pip install's bin/ and
# share/ work alike), then in the source tree (the build tree's program, which is not installed).
set(DKF_PLOT_SCRIPT_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/plot_results.py)
set(DKF_PLOT_SCRIPT_SOURCE ${DKF_PLOT_SCRIPT_SOURCE} PARENT_SCOPE)
file(RELATIVE_PATH DKF_PLOT_SCRIPT_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/dkf/plot_results.py)
# Debian's interpreter: the one with python3-matplotlib and python3-numpy (a virtual environment's
# python3 first on PATH may have neither). `dkf plot --python` overrides it.
set(DKF_PLOT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter dkf plot runs (needs matplotlib)")
configure_file(build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/build_info.hpp @ONLY)
target_include_directories(dkf PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
