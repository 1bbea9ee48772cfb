cmake_minimum_required(VERSION 3.25)
project(dkf VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DKF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DKF_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(DKF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Warnings for our own targets only (dependencies are included as SYSTEM by their imported targets).
add_library(dkf_warnings INTERFACE)
target_compile_options(dkf_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(DKF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

# Library layers, innermost first: learn (pure sequence models) and the navigation core know nothing of files;
# io reads and writes; cli is the terminal.
add_subdirectory(src/learn)
add_subdirectory(src)
add_subdirectory(src/io)
add_subdirectory(src/cli)

if(DKF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DKF_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
