dkf_add_test(test_learn
  SOURCES test_gradients.cpp test_trainer.cpp test_serialize.cpp test_pytorch_golden.cpp test_learning.cpp
  LIBS dkf_learn)
# Separate binary: it needs the io layer, which links the navigation core.
dkf_add_test(test_learn_io
  SOURCES test_model_file.cpp test_matrix_csv.cpp
  LIBS dkf_io)
