dkf_add_test(test_filter SOURCES test_jacobian.cpp test_ekf_update.cpp test_discretize.cpp LIBS dkf_core)
