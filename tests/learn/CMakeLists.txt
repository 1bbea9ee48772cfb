dkf_add_test(test_learn
  SOURCES test_gradients.cpp
  LIBS dkf_learn)
