# A project outside dkf that uses an installed dkf as a user would (docs/install.md); built and run
# by scripts/test-install.sh against a fresh `cmake --install` prefix:
#   cmake -S tests/install_consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=<prefix>
# Not part of the dkf build itself (the root CMakeLists.txt does not add this folder).
cmake_minimum_required(VERSION 3.25)
project(dkf_install_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(dkf 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dkf::dkf)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
