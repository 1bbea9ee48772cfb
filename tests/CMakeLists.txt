include(GoogleTest)
# Every executable made by dkf_add_test (not the long run): what scripts/test-sanitizers.sh builds.
add_custom_target(dkf_tests)
# The precompiled header of the test executables (DKF_PCH): built once, in a small executable of its
# own that has the flags of a test linking dkf_core (dkf_core, dkf_io or dkf_app: their tests compile
# with the same definitions and options), and reused by each of those tests (REUSE_FROM). The tests that
# link only dkf_learn compile without fmt's FMT_SHARED, which a precompiled header must match: they
# share a second one (dkf_test_learn_pch). The headers: what nearly every test file includes, and
# the library headers' Eigen.
if(DKF_PCH)
  foreach(host_lib dkf_core dkf_learn)
    set(host dkf_test_pch)
    if(host_lib STREQUAL "dkf_learn")
      set(host dkf_test_learn_pch)
    endif()
    add_executable(${host} pch_host.cpp)
    target_link_libraries(${host} PRIVATE ${host_lib} GTest::gtest dkf_warnings)
    target_compile_definitions(${host} PRIVATE DKF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_precompile_headers(${host} PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Cholesky> <cmath>
                              <string> <vector>)
  endforeach()
endif()
# dkf_add_test(<name> SOURCES ... LIBS ...): one GoogleTest binary, its cases registered with CTest.
function(dkf_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  add_dependencies(dkf_tests ${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main dkf_warnings)
  target_compile_definitions(${name} PRIVATE DKF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(DKF_PCH AND T_LIBS MATCHES "dkf_core|dkf_io|dkf_app")
    target_precompile_headers(${name} REUSE_FROM dkf_test_pch)
  elseif(DKF_PCH AND T_LIBS STREQUAL "dkf_learn")
    target_precompile_headers(${name} REUSE_FROM dkf_test_learn_pch)
  endif()
  if(DKF_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "DKF_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# Every layer's tests. A missing folder is an error, not a silently smaller test suite.
foreach(layer geodesy ins filter eval sim pipeline io learn dkf motion)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    message(FATAL_ERROR "tests/${layer}/CMakeLists.txt is missing (tests/CMakeLists.txt lists the layers)")
  endif()
  add_subdirectory(${layer})
endforeach()

# The Python module's test (tests/python), only when the module is built (DKF_BUILD_PYTHON; off
# without pybind11 / python3-dev and under the sanitizers).
if(DKF_BUILD_PYTHON)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
    message(FATAL_ERROR "tests/python/CMakeLists.txt is missing while DKF_BUILD_PYTHON is on")
  endif()
  add_subdirectory(python)
endif()

# The command-line program as installed users meet it: `dkf --version` is the project's version
# (src/cli/build_info.hpp.in), and `dkf plot` (tests/python/test_plot.py: the figures of a short
# simulated run, the refusals) with the Python it runs, which needs matplotlib
# (python3-matplotlib, deps/debian-packages.txt). Neither needs the Python module.
add_test(NAME cli.version COMMAND dkf --version)
# Label "cli": these run the program, which scripts/test-sanitizers.sh does not build (it runs the
# test executables only and leaves out -L cli).
set_tests_properties(cli.version PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "^dkf ${PROJECT_VERSION}\n$")
add_test(NAME cli.plot
         COMMAND ${DKF_PLOT_PYTHON} -m unittest -v test_plot
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(cli.plot PROPERTIES
  LABELS "python;cli"
  TIMEOUT 120
  ENVIRONMENT "DKF_SOURCE_DIR=${PROJECT_SOURCE_DIR};DKF_CLI=$<TARGET_FILE:dkf>;PYTHONDONTWRITEBYTECODE=1")

# The shipped motion models by name (models/, docs/motion.md "Using the shipped model"): a 10 Hz
# drive is refused by the 100 Hz model naming both rates; an unknown name lists the shipped ones.
add_test(NAME cli.shipped_model_rate
         COMMAND dkf ekf -c config/kitti_0034_10hz_nhc.yaml --motion-model kitti_car_100hz --imu-only
                 --no-study -o ${CMAKE_CURRENT_BINARY_DIR}/cli_shipped_model_rate
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.shipped_model_rate PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "kitti_car_100hz: the motion model was trained on 100 Hz IMU data, but .+ is 9[.][0-9]+ Hz: train one for this rate")
add_test(NAME cli.shipped_model_unknown
         COMMAND dkf ekf -c config/kitti_0034_10hz_nhc.yaml --motion-model kitti_truck_10hz --imu-only
                 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_shipped_model_unknown
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.shipped_model_unknown PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "motion model 'kitti_truck_10hz': no such file, nor a shipped model \\(shipped: kitti_car_100hz, kitti_car_10hz;")

# dkf eval odometry --frames (a KITTI odometry sequence's frame range): a reversed range is refused
# naming the option, before any file is read.
add_test(NAME cli.odometry_frames_refused
         COMMAND dkf eval odometry -s CMakeLists.txt -r CMakeLists.txt --frames 5170-1100
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.odometry_frames_refused PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "--frames '5170-1100': expected FIRST-LAST, two frame indices with FIRST <= LAST")

# On the MEMS drive, whose IMU sits upside down and backwards in the car: taken as it is (no alignment
# into the vehicle frame) it is refused by the KITTI model's specific-force check naming both; so is
# an accelerometer in g read as m/s^2.
add_test(NAME cli.shipped_model_axes
         COMMAND dkf ekf -c config/mems_0708_nhc.yaml --motion-model kitti_car_100hz --set align.mounting=given
                 --set "align.mounting_rpy_deg=[0,0,0]" --no-study --outages none
                 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_shipped_model_axes
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.shipped_model_axes PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "kitti_car_100hz was trained on an IMU whose mean specific force is [(].+[)] m/s\\^2 in its FRD axes; the first 5 s of .+ give [(].+[)] m/s\\^2, turned by 1[0-9][0-9] deg: the data's axes or the IMU's mounting are not the model's")
add_test(NAME cli.shipped_model_units
         COMMAND dkf ekf -c config/mems_0708_nhc.yaml --motion-model kitti_car_100hz --set data.imu.csv.accel_unit=mps2
                 --no-study --outages none -o ${CMAKE_CURRENT_BINARY_DIR}/cli_shipped_model_units
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.shipped_model_units PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "times the magnitude: the accelerometer's units are not the model's m/s\\^2")

# Every shipped configuration run by its command (tests/cli/dry_run_shipped_configs.sh: dkf ekf
# --no-study, dkf simulate --duration 60): what Config.EveryShippedConfigurationLoads only parses.
add_test(NAME cli.shipped_configs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/dry_run_shipped_configs.sh $<TARGET_FILE:dkf>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.shipped_configs PROPERTIES LABELS cli TIMEOUT 300)

# The command line against docs/configuration.md's option tables, and its exit statuses
# (tests/python/test_cli_docs.py): plain Python, so it runs whether or not the module is built.
find_program(DKF_PYTHON3 NAMES python3)
# dkf_add_cli_python_test(<name> <module> <timeout_s>): a plain-Python test of the dkf program in
# tests/python (no module needed), run with DKF_CLI and DKF_SOURCE_DIR, labelled cli.
function(dkf_add_cli_python_test name module timeout_s)
  add_test(NAME ${name}
           COMMAND ${DKF_PYTHON3} -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(${name} PROPERTIES
    LABELS cli
    TIMEOUT ${timeout_s}
    ENVIRONMENT "DKF_SOURCE_DIR=${PROJECT_SOURCE_DIR};DKF_CLI=$<TARGET_FILE:dkf>;PYTHONDONTWRITEBYTECODE=1")
endfunction()
if(DKF_PYTHON3)
  dkf_add_cli_python_test(cli.docs test_cli_docs 60)
  # motion_adapt: through dkf stream and dkf ekf (tests/python/test_motion_adapt_cli.py).
  dkf_add_cli_python_test(cli.motion_adapt test_motion_adapt_cli 120)
  # dkf stream against dkf ekf on the same records, and late fixes (tests/python/test_stream_parity.py).
  dkf_add_cli_python_test(cli.stream_parity test_stream_parity 300)
  # Multi-drive training against its golden file (tests/python/test_multi_drive_training.py).
  dkf_add_cli_python_test(cli.multi_drive_training test_multi_drive_training 120)
endif()
