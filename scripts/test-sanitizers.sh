#!/usr/bin/env bash
# Builds dkf with AddressSanitizer and UndefinedBehaviorSanitizer (DKF_SANITIZE) in build-asan/ and runs
# the whole test suite there; any sanitizer report fails the test that triggered it. The 24-hour
# long-run test (label "long") is left out: it is a pure-arithmetic loop with no parsing and no
# allocation per epoch, and under the sanitizers it would take minutes; scripts/test.sh runs it.
# -O1: the sanitizers' recommended level (readable reports); it also compiles much faster than -O2.
# Usage: scripts/test-sanitizers.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-asan}"
start=$SECONDS
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" -DDKF_SANITIZE=ON -DDKF_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"${DKF_JOBS:-$(nproc)}"
built=$SECONDS
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
cd "$build"
ctest --output-on-failure -j"$(nproc)" -LE long --timeout 900
echo "sanitizer suite: build $((built - start)) s, tests $((SECONDS - built)) s"
