# Sourced by scripts/test-sanitizers.sh and scripts/fuzz.sh: configures the one clang tree that both
# build in (default build-asan/). The whole library is compiled once with AddressSanitizer and
# UndefinedBehaviorSanitizer (DKF_SANITIZE) plus libFuzzer's coverage instrumentation
# (DKF_BUILD_FUZZ: -fsanitize=fuzzer-no-link); the test executables link it as they are, each fuzz
# target adds libFuzzer's main (-fsanitize=fuzzer) at its link. The coverage hooks are no-ops outside
# a fuzzer (the sanitizer runtime defines them weakly), so the tests run as in a plain sanitized build.
# -O1: the sanitizers' and libFuzzer's recommended level (readable reports; compiles much faster than
# -O2). -g1: line tables only, all a report's stack trace (function, file:line) needs.
# The tests are unity builds (DKF_UNITY_TESTS): about half the compile time of the test files here.
# DKF_ARCH (default native) picks the instruction set (src/learn/CMakeLists.txt); both scripts must be
# given the same one to share the tree (.ci/run passes x86-64-v3), or the second rebuilds everything.
dkf_configure_sanitized_tree() {
  local root="$1" build="$2" args=()
  local cache="$build/CMakeCache.txt"
  # A tree configured by an older script (gcc, or another generator) is configured afresh: CMake can
  # change neither in place.
  if [[ -f "$cache" ]] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' "$cache"; then
    rm -rf "$cache" "$build/CMakeFiles"
  fi
  if [[ ! -f "$cache" ]] && command -v ninja >/dev/null; then
    args+=(-G Ninja)
  fi
  cmake -S "$root" -B "$build" "${args[@]}" -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DDKF_SANITIZE=ON -DDKF_BUILD_FUZZ=ON -DDKF_BUILD_TESTS=ON -DDKF_UNITY_TESTS=ON -DDKF_UNITY_IO=ON -DDKF_BUILD_BENCH=OFF \
    -DDKF_ARCH="${DKF_ARCH:-native}" >/dev/null
}
