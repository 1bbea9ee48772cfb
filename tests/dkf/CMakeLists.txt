dkf_add_test(test_dkf SOURCES test_deep_filter.cpp LIBS dkf_app)
