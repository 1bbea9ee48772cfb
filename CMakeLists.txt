cmake_minimum_required(VERSION 3.25)
project(dkf VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Installation folders (bin, lib, include, share; lib/<multiarch> under /usr on Debian).
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DKF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DKF_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(DKF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DKF_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)
option(DKF_BUILD_PYTHON "Build the Python module dkf (python/, docs/python.md) if pybind11 and Python are found" ON)
# Each test executable compiled as a few large translation units (CMake's unity build): the GoogleTest
# and Eigen headers are parsed, and their templates instantiated, once per batch instead of once per
# file. Used by the sanitizer suite (scripts/test-sanitizers.sh), where it saves most; off by default
# so that an ordinary build still compiles every test file on its own (missing includes show).
option(DKF_UNITY_TESTS "Build each test executable as a unity build (batches of test files)" OFF)
# dkf_io's files are small and dominated by the yaml-cpp, nlohmann-json and fmt headers: compiled in
# batches of 8 they cost half the CPU time. Off by default, so that an ordinary build compiles each
# on its own; CI turns it on (.ci/run).
option(DKF_UNITY_IO "Build dkf_io and dkf_app as unity builds (batches of 8 files)" OFF)
option(DKF_UNITY_FRONTENDS "Build the command-line program and the Python module as unity builds (src/cli, python)" ON)
# Precompiled headers: Eigen (and fmt, GoogleTest, the common standard headers) parsed once per
# target instead of once per translation unit, for dkf_core (src/CMakeLists.txt) and the test
# executables (one shared by most of them, tests/CMakeLists.txt). Not for dkf_learn: its nine files
# are dominated by code generation, and clang compiled them slower with one. With ccache, set
# CCACHE_SLOPPINESS=pch_defines,time_macros: without it ccache caches none of these compiles.
option(DKF_PCH "Precompiled headers for the libraries and the tests" ON)

# The Python module (python/, docs/python.md). Decided before the libraries are defined: the module
# links the static libraries into a shared object, so they must be position-independent code.
if(DKF_BUILD_PYTHON AND (DKF_SANITIZE OR DKF_BUILD_FUZZ))
  # A sanitized extension cannot be loaded by an unsanitized interpreter (the runtime must come first).
  message(STATUS "dkf: Python module off (DKF_SANITIZE or DKF_BUILD_FUZZ is on)")
  set(DKF_BUILD_PYTHON OFF)
endif()
if(DKF_BUILD_PYTHON)
  # The system interpreter: the one that has NumPy (a virtual environment first on PATH may not).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the dkf module is built for and tested with")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(STATUS "dkf: Python module skipped: needs python3-dev and pybind11-dev (deps/debian-packages.txt)")
    set(DKF_BUILD_PYTHON OFF)
  else()
    message(STATUS "dkf: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION})")
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  endif()
endif()

# Warnings for our own targets only (dependencies are included as SYSTEM by their imported targets).
# The libraries link it as $<BUILD_INTERFACE:dkf_warnings>: a static library's private links are part
# of its exported interface, and a project using an installed dkf gets neither our warnings nor a
# target it cannot find.
add_library(dkf_warnings INTERFACE)
target_compile_options(dkf_warnings INTERFACE -Wall -Wextra -Wpedantic)
# No fused multiply-adds the source does not ask for: GCC in ISO mode (-std=c++20) contracts none,
# clang contracts a*b+c within an expression by default (on an FMA instruction set: native,
# x86-64-v3). Off, clang rounds as GCC does. (No output of the shipped configurations was seen to
# change with it: the clang sanitizer tree wrote the same bytes with and without it.)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-ffp-contract=off)
endif()
# LLVM's linker when it is installed (Debian package lld): the test executables link the static
# libraries with debug information, and GNU ld spent minutes of CI time on that.
option(DKF_LLD "Link with lld when ld.lld is found" ON)
if(DKF_LLD)
  find_program(DKF_LD_LLD ld.lld)
  if(DKF_LD_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()
if(DKF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
include(cmake/dkfGeographicLibTarget.cmake)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
# Derivative-free search for the few numbers tuned through the filter (eval/motion_tuning.hpp); the
# C library with the header-only C++ wrapper nlopt.hpp (Debian: libnlopt-dev, libnlopt-cxx-dev).
find_package(NLopt REQUIRED)

# Library layers, innermost first: learn (pure sequence models) and the navigation core know nothing of files;
# io reads and writes; cli is the terminal.
add_subdirectory(src/learn)
add_subdirectory(src)
add_subdirectory(src/io)
add_subdirectory(src/app)
add_subdirectory(src/cli)

# ---- The dkf program's memory (issue 23; measurements in docs/results/memory.md) ----
# Peak RSS counts every page of the program and its shared libraries that a run touches: a shared
# library costs its symbol tables and relocated data besides its code. Two of the libraries the
# program links are also shipped as static archives by the Debian packages the build needs already
# (libgcc-12-dev with g++: libgomp.a; libyaml-cpp-dev: libyaml-cpp.a): linked into the program they
# cost only the code it runs (0.25 MB less on the kitti_0034_100hz run, no change in speed). Only
# for the program: the Python module and the installed libraries keep the shared ones (a second
# OpenMP runtime in a Python process beside NumPy's or PyTorch's would oversubscribe the cores).
# lld resolves from an archive named anywhere on the line before the shared library; --as-needed
# then drops the shared one. keep-text-section-prefix: lld keeps GCC's start-up and cold code in
# sections of their own (GNU ld does so by default), so the code a run executes lies on fewer
# pages (0.15 MB).
option(DKF_STATIC_PROGRAM_LIBS "Link libgomp and yaml-cpp statically into the dkf program" ON)
if(DKF_STATIC_PROGRAM_LIBS)
  # GCC's OpenMP runtime only with GCC (clang's -fopenmp calls libomp's entry points instead).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgomp.a
                    OUTPUT_VARIABLE DKF_GOMP_STATIC OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  find_library(DKF_YAML_CPP_STATIC NAMES libyaml-cpp.a)
  foreach(lib IN ITEMS "${DKF_GOMP_STATIC}" "${DKF_YAML_CPP_STATIC}")
    if(IS_ABSOLUTE "${lib}" AND EXISTS "${lib}")
      target_link_libraries(dkf PRIVATE "${lib}")
    elseif(lib)
      message(STATUS "dkf: ${lib} not found: the program links the shared library")
    endif()
  endforeach()
  target_link_options(dkf PRIVATE -Wl,--as-needed)
endif()
if(DKF_LD_LLD)
  target_link_options(dkf PRIVATE -Wl,-z,keep-text-section-prefix)
endif()
# ---- end of the program's memory ----
if(DKF_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/dkfInstall.cmake)

if(DKF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DKF_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(DKF_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
