dkf_add_test(test_learn
  SOURCES test_gradients.cpp test_trainer.cpp test_serialize.cpp test_pytorch_golden.cpp test_learning.cpp
          test_conv_net.cpp test_conv_serialize.cpp test_conv_golden.cpp
  LIBS dkf_learn)
# Separate binary: it needs the io layer, which links the navigation core.
dkf_add_test(test_learn_io
  SOURCES test_model_file.cpp test_matrix_csv.cpp
  LIBS dkf_io)
# The learn layer compiled again with Eigen's run-time allocation check armed (assertions on).
file(GLOB DKF_LEARN_SOURCES_FOR_TEST CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/learn/*.cpp)
dkf_add_test(test_learn_no_malloc
  SOURCES test_no_malloc.cpp ${DKF_LEARN_SOURCES_FOR_TEST}
  LIBS dkf_learn)
target_compile_definitions(test_learn_no_malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(test_learn_no_malloc PRIVATE -UNDEBUG)
# Never a unity build: the learn sources' file-local helpers (uniform01, splitmix64) share names.
set_target_properties(test_learn_no_malloc PROPERTIES UNITY_BUILD OFF)
# Compiled on their own in unity builds (DKF_UNITY_TESTS): their file-local helpers (random_matrix,
# message_of, reseal, rel_err, the fixtures) have the names of the other files' helpers.
set_source_files_properties(test_conv_net.cpp test_conv_serialize.cpp test_conv_golden.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
