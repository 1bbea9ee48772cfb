#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer (clang) in build-asan/ and
# runs it there; any sanitizer report fails the test that triggered it. The tree is shared with the
# fuzz targets (scripts/lib/sanitized-tree.sh says how it is configured), so scripts/fuzz.sh after
# this script compiles only the fuzz targets' own files. The 24-hour long-run test (label "long") is
# left out: it is a pure-arithmetic loop with no parsing and no allocation per epoch, and under the
# sanitizers it would take minutes; scripts/test.sh runs it. The cases listed in
# tests/sanitizer-skip.txt (long statistical repetitions, each with a cheaper sibling that runs
# here) are left out too; scripts/test.sh runs them.
# Only the test executables are built: the CLI is not run by any test here (the tests that run it,
# label "cli", and the Python module's test are left to scripts/test.sh), and the long-run test is
# left out anyway.
# DKF_ARCH (default native) picks the instruction set; CI passes x86-64-v3 so that the portable build
# is compiled and tested once.
# Usage: scripts/test-sanitizers.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-asan}"
# shellcheck source=lib/sanitized-tree.sh
source "$root/scripts/lib/sanitized-tree.sh"
start=$SECONDS
dkf_configure_sanitized_tree "$root" "$build"
# dkf_tests: every test executable but the long run's (tests/CMakeLists.txt), which is not run here.
cmake --build "$build" -j"${DKF_JOBS:-$(nproc)}" --target dkf_tests
built=$SECONDS
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
cd "$build"
# The skip list, as one anchored regular expression; a listed name that no test has is an error, so
# that a renamed test cannot drop out of the list unnoticed while its new name runs here anyway.
mapfile -t skip < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' -e '/^$/d' "$root/tests/sanitizer-skip.txt")
known="$(ctest -N | sed -n 's/^ *Test *#[0-9]*: //p')"
for name in "${skip[@]}"; do
  if ! grep -qxF "$name" <<<"$known"; then
    echo "tests/sanitizer-skip.txt: no test is named '$name'" >&2
    exit 1
  fi
done
skip_regex="^($(IFS='|'; echo "${skip[*]}" | sed 's/\./\\./g'))\$"
ctest --output-on-failure -j"$(nproc)" -LE "^(long|cli)$" -E "$skip_regex" --timeout 900
echo "sanitizer suite: build $((built - start)) s, tests $((SECONDS - built)) s"
