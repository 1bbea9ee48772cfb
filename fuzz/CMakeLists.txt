# libFuzzer targets, one per parser (docs/robustness.md). Built with clang only (libFuzzer is part of
# clang's runtime: Debian's clang and libclang-rt-14-dev); scripts/fuzz.sh configures a build for them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DKF_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# The libraries get coverage instrumentation so that the fuzzer sees the parsers' branches; the
# fuzzer's main() comes with each target's link flag only.
foreach(lib dkf_learn dkf_core dkf_io dkf_app)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
endforeach()

set(DKF_FUZZ_TARGETS csv_table kitti_csv dkf_csv run_config deep_config profile model kitti_timestamp
    rtklib_pos rtklib_timetag csv_imu kfgins ubx nmea)
foreach(t ${DKF_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE dkf_app dkf_warnings)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
