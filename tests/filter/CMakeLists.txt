dkf_add_test(test_filter SOURCES test_jacobian.cpp test_ekf_update.cpp test_discretize.cpp LIBS dkf_core)
dkf_add_test(test_runner SOURCES test_time_screen.cpp test_runner.cpp test_outage_study.cpp LIBS dkf_core)
