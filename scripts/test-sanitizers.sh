#!/usr/bin/env bash
# Builds dkf with AddressSanitizer and UndefinedBehaviorSanitizer (DKF_SANITIZE) in build-asan/ and runs
# the whole test suite there; any sanitizer report fails the test that triggered it. The 24-hour
# long-run test (label "long") is left out: it is a pure-arithmetic loop with no parsing and no
# allocation per epoch, and under the sanitizers it would take minutes; scripts/test.sh runs it.
# -O1: the sanitizers' recommended level (readable reports); it also compiles much faster than -O2.
# -g1: line tables only, which is all a sanitizer report's stack trace (function, file:line) needs;
# full -g cost 23 % more compile time on tests/io/test_config.cpp and 5 % on src/learn/recurrent.cpp
# (GCC 12, -O1 with both sanitizers, measured on a loaded machine).
# Only the test executables are built: the CLI is not run by any test here (the Python test that
# runs it is off under the sanitizers), and the long-run test is left out anyway.
# DKF_ARCH (default native) picks the instruction set (src/learn/CMakeLists.txt); CI passes
# x86-64-v3 so that the portable build is compiled and tested once.
# Usage: scripts/test-sanitizers.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-asan}"
start=$SECONDS
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DDKF_SANITIZE=ON -DDKF_BUILD_BENCH=OFF -DDKF_ARCH="${DKF_ARCH:-native}" >/dev/null
# Every test executable that ctest runs here: the names dkf_add_test gave them (test_*), without the
# long run (label "long", not run below).
mapfile -t targets < <(cmake --build "$build" --target help | sed -n 's/^\.\.\. \(test_[A-Za-z0-9_]*\).*/\1/p' | grep -vx test_long_run)
((${#targets[@]})) || { echo "test-sanitizers: no test targets found in $build" >&2; exit 1; }
cmake --build "$build" -j"${DKF_JOBS:-$(nproc)}" --target "${targets[@]}"
built=$SECONDS
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
cd "$build"
ctest --output-on-failure -j"$(nproc)" -LE long --timeout 900
echo "sanitizer suite: build $((built - start)) s, tests $((SECONDS - built)) s"
