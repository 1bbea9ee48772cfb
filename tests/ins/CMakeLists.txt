dkf_add_test(test_ins SOURCES test_strapdown.cpp test_schuler.cpp test_increments.cpp test_alignment.cpp LIBS dkf_core)
