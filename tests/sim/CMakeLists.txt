dkf_add_test(test_sim SOURCES test_kinematic_truth.cpp LIBS dkf_core)
dkf_add_test(test_simulator SOURCES test_simulator.cpp test_imu_errors.cpp test_consistency.cpp test_gnss_gm_consistency.cpp test_unaided_consistency.cpp test_allan.cpp LIBS dkf_core)
dkf_add_test(test_sim_io SOURCES test_sim_io.cpp LIBS dkf_app)
# Its file-local config() and monte_carlo() have the names of test_consistency's helpers.
set_source_files_properties(test_gnss_gm_consistency.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Its file-local Mc, monte_carlo() and inside() would clash with the other consistency tests' helpers.
set_source_files_properties(test_unaided_consistency.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
