# The command-line program. Each subcommand lives in its own cmd_<name>.cpp, its file-local names in
# a namespace named after the file (cmd_<name>), so that the files can share a translation unit.
file(GLOB DKF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dkf ${DKF_CLI_SOURCES})
target_link_libraries(dkf PRIVATE dkf_io CLI11::CLI11 fmt::fmt dkf_warnings)
set_target_properties(dkf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# A unity build (DKF_UNITY_FRONTENDS, default ON): CLI11 is header-only (Debian's 2.1 has no compiled
# mode), so every file that registers a command compiled CLI11's App and Option code again, about
# 12 s of CPU per file; two translation units compile it twice instead of 17 times.
if(DKF_UNITY_FRONTENDS)
  set_target_properties(dkf PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 9)
endif()
