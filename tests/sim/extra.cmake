dkf_add_test(test_simulator SOURCES test_simulator.cpp LIBS dkf_core)
