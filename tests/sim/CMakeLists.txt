dkf_add_test(test_sim SOURCES test_kinematic_truth.cpp LIBS dkf_core)
include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake OPTIONAL)
