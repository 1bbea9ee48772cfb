dkf_add_test(test_learn
  SOURCES test_gradients.cpp test_trainer.cpp test_serialize.cpp test_pytorch_golden.cpp test_learning.cpp
          test_conv_net.cpp test_conv_serialize.cpp test_conv_golden.cpp test_gemm.cpp
  LIBS dkf_learn)
# Separate binary: it needs the io layer, which links the navigation core.
dkf_add_test(test_learn_io
  SOURCES test_model_file.cpp test_matrix_csv.cpp
  LIBS dkf_io)
# The learn layer as every target links it (compiled once), with the heap allocations of the checked
# windows counted (test_no_malloc.cpp): operator new is replaced there, and the linker sends the calls
# of the C allocation functions from the statically linked code (Eigen's, inlined into dkf_learn) to
# the file's counting __wrap_ functions.
dkf_add_test(test_learn_no_malloc
  SOURCES test_no_malloc.cpp
  LIBS dkf_learn)
target_link_options(test_learn_no_malloc PRIVATE
  LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=aligned_alloc,--wrap=posix_memalign)
# Compiled on their own in unity builds (DKF_UNITY_TESTS): their file-local helpers (random_matrix,
# message_of, reseal, rel_err, the fixtures) have the names of the other files' helpers.
set_source_files_properties(test_conv_net.cpp test_conv_serialize.cpp test_conv_golden.cpp test_gemm.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
