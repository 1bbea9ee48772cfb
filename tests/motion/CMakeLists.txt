dkf_add_test(test_motion SOURCES test_motion_head.cpp test_motion_data.cpp test_learned_source.cpp test_motion_consistency.cpp LIBS dkf_core)
dkf_add_test(test_motion_io SOURCES test_motion_model_file.cpp LIBS dkf_io)
