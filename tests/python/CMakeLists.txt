# The Python module's test: plain unittest, run by the interpreter the module was built for, with the
# build's module folder first on PYTHONPATH and the source tree as the working directory (the
# configurations' data paths are relative to it). DKF_CLI: the dkf program, to compare results with.
add_test(NAME python.bindings
         COMMAND ${Python3_EXECUTABLE} -m unittest -v test_bindings
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python.bindings PROPERTIES
  LABELS python
  TIMEOUT 120
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:dkf_python>:${CMAKE_CURRENT_SOURCE_DIR};DKF_SOURCE_DIR=${PROJECT_SOURCE_DIR};DKF_CLI=$<TARGET_FILE:dkf>;PYTHONDONTWRITEBYTECODE=1")
# The push API (dkf.Filter) against run_ekf and `dkf ekf`, and the model-file arrays; it runs the
# dkf program (simulate, ekf), hence the cli label.
add_test(NAME python.push
         COMMAND ${Python3_EXECUTABLE} -m unittest -v test_push
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python.push PROPERTIES
  LABELS "python;cli"
  TIMEOUT 120
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:dkf_python>:${CMAKE_CURRENT_SOURCE_DIR};DKF_SOURCE_DIR=${PROJECT_SOURCE_DIR};DKF_CLI=$<TARGET_FILE:dkf>;PYTHONDONTWRITEBYTECODE=1")
