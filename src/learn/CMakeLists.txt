# Sequence models (RNN, LSTM, GRU) on Eigen; depends on nothing of navigation.
option(DKF_NATIVE "Compile for the host CPU (-march=native, AVX-512 off): AVX2/FMA matrix products" ON)
find_package(OpenMP REQUIRED)
file(GLOB DKF_LEARN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dkf_learn STATIC ${DKF_LEARN_SOURCES})
target_include_directories(dkf_learn PUBLIC ${PROJECT_SOURCE_DIR}/src)
# OpenMP only inside the learn layer: Eigen's matrix products then honour set_num_threads().
target_compile_options(dkf_learn PRIVATE ${OpenMP_CXX_FLAGS})
target_link_libraries(dkf_learn PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE dkf_warnings)
if(DKF_NATIVE)
  # Public: every translation unit that shares Eigen objects with this one must agree on the
  # vector width, or Eigen's alignment assumptions differ across the boundary.
  # AVX-512 stays off: GCC 12 reports false maybe-uninitialized warnings inside its AVX-512
  # intrinsics when Eigen uses them, in every target that links this one.
  target_compile_options(dkf_learn PUBLIC -march=native -mno-avx512f)
endif()
