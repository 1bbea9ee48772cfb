# dkf_add_bench(<name> SOURCES ... LIBS ...): one Google Benchmark binary (not run by ctest).
function(dkf_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark dkf_warnings)
  target_compile_definitions(${name} PRIVATE DKF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

foreach(part nav learn dkf motion)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()
