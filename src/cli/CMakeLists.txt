# The command-line program. Each subcommand lives in its own cmd_<name>.cpp.
file(GLOB DKF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dkf ${DKF_CLI_SOURCES})
target_link_libraries(dkf PRIVATE dkf_io CLI11::CLI11 fmt::fmt dkf_warnings)
set_target_properties(dkf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
