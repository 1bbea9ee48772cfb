# Sequence models (RNN, LSTM, GRU) on Eigen; depends on nothing of navigation.
# The instruction set of every target (docs/learn.md): native (default) for the host CPU, AVX-512 off;
# x86-64-v3 for a portable build that runs on any AVX2/FMA x86-64 (Intel Haswell, AMD Zen and later);
# x86-64-v2 / x86-64 for older ones; none for the compiler's default. The older switch
# -DDKF_NATIVE=OFF still means none.
set(DKF_ARCH native CACHE STRING "Instruction set: native | x86-64-v3 | x86-64-v2 | x86-64 | none")
set_property(CACHE DKF_ARCH PROPERTY STRINGS native x86-64-v3 x86-64-v2 x86-64 none)
if(DEFINED DKF_NATIVE AND NOT DKF_NATIVE)
  set(DKF_ARCH none)
endif()
if(NOT DKF_ARCH MATCHES "^(native|x86-64-v3|x86-64-v2|x86-64|none)$")
  message(FATAL_ERROR "DKF_ARCH='${DKF_ARCH}' is not one of native, x86-64-v3, x86-64-v2, x86-64, none")
endif()
message(STATUS "dkf: instruction set ${DKF_ARCH}")
find_package(OpenMP REQUIRED)
file(GLOB DKF_LEARN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dkf_learn STATIC ${DKF_LEARN_SOURCES})
target_include_directories(dkf_learn PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dkf>)
# OpenMP only inside the learn layer: Eigen's matrix products then honour set_num_threads().
target_compile_options(dkf_learn PRIVATE ${OpenMP_CXX_FLAGS})
target_link_libraries(dkf_learn PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE $<BUILD_INTERFACE:dkf_warnings>)
# Eigen/Core is parsed once instead of once per file (about 1.5 s each, in each build tree).
if(DKF_PCH)
  target_precompile_headers(dkf_learn PRIVATE <Eigen/Core> <algorithm> <cmath> <cstdint> <string> <vector>)
endif()
# Public: every translation unit that shares Eigen objects with this one must agree on the vector
# width, or Eigen's alignment assumptions differ across the boundary.
if(DKF_ARCH STREQUAL "native")
  # AVX-512 stays off: GCC 12 reports false maybe-uninitialized warnings inside its AVX-512
  # intrinsics when Eigen uses them, in every target that links this one.
  target_compile_options(dkf_learn PUBLIC -march=native -mno-avx512f)
elseif(NOT DKF_ARCH STREQUAL "none")
  target_compile_options(dkf_learn PUBLIC -march=${DKF_ARCH})
endif()
