dkf_add_test(test_learn
  SOURCES test_gradients.cpp test_trainer.cpp
  LIBS dkf_learn)
