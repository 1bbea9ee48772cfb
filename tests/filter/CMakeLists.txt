dkf_add_test(test_filter SOURCES test_jacobian.cpp test_vehicle_measurement.cpp test_ekf_update.cpp test_discretize.cpp test_rts_smoother.cpp test_gnss_gm.cpp LIBS dkf_core)
dkf_add_test(test_runner SOURCES test_time_screen.cpp test_filter_stream.cpp test_gnss_gate.cpp test_unaided_noise.cpp LIBS dkf_core)
# 24 h at 100 Hz (8.64 million epochs, ~20 s in Release): one CTest test labelled "long" so that slow
# builds (the sanitizer suite) can leave it out with -LE long.
add_executable(test_long_run test_long_run.cpp)
target_link_libraries(test_long_run PRIVATE dkf_core GTest::gtest GTest::gtest_main dkf_warnings)
add_test(NAME long_run_24h COMMAND test_long_run)
set_tests_properties(long_run_24h PROPERTIES LABELS long TIMEOUT 600)
# Compiled on its own in unity builds (DKF_UNITY_TESTS): its file-local Drive and options() have the
# names of other files' helpers in test_runner.
set_source_files_properties(test_gnss_gate.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Its file-local start(), fix_offset() and options() have the names of test_ekf_update's helpers.
set_source_files_properties(test_gnss_gm.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Its file-local Drive, make_drive(), options() and run() have the names of test_gnss_gate's helpers.
set_source_files_properties(test_unaided_noise.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
