dkf_add_test(test_eval SOURCES test_odometry.cpp LIBS dkf_core)
