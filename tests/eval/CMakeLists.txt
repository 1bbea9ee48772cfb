dkf_add_test(test_eval SOURCES test_reference_motion.cpp test_odometry.cpp test_gnss_faults.cpp test_motion_tuning.cpp test_dataset_window.cpp LIBS dkf_core)
