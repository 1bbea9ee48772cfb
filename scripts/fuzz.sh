#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang) and runs each for N seconds (default 60: the documented
# longer run; CI runs 10). Seeds come from fuzz/corpus/<target>/ (kept read-only); what the fuzzer finds
# goes to build-fuzz/corpus/<target>/ and crash inputs to build-fuzz/artifacts/. Exits 1 if any target
# crashed, leaked, hung or ran out of memory. Usage: scripts/fuzz.sh [seconds] [target ...]
# -O1 as libFuzzer recommends; -g1 (line tables) is what a crash report's stack trace needs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift || true
build="${DKF_FUZZ_BUILD_DIR:-$root/build-fuzz}"
all=(csv_table kitti_csv dkf_csv run_config deep_config profile model kitti_timestamp rtklib_pos rtklib_timetag csv_imu kfgins)
targets=("$@")
((${#targets[@]})) || targets=("${all[@]}")

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_CXX_COMPILER=clang++ \
  -DDKF_BUILD_FUZZ=ON -DDKF_BUILD_TESTS=OFF -DDKF_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"${DKF_JOBS:-$(nproc)}" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
mkdir -p "$build/artifacts"
failed=()
printf '%-16s %8s %12s %s\n' target seconds executions result
for t in "${targets[@]}"; do
  work="$build/corpus/$t"
  mkdir -p "$work"
  log="$build/fuzz_$t.log"
  # -timeout: one input taking over 10 s is a hang; -rss_limit_mb: a parser that allocates without bound.
  if "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
       -print_final_stats=1 -artifact_prefix="$build/artifacts/${t}-" "$work" "$root/fuzz/corpus/$t" >"$log" 2>&1; then
    result=ok
  else
    result="FAILED (log: $log)"
    failed+=("$t")
  fi
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  took="$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)"
  printf '%-16s %8s %12s %s\n' "$t" "${took:-?}" "${runs:-?}" "$result"
done
if ((${#failed[@]})); then
  echo "fuzz: crashes in ${failed[*]}; inputs in $build/artifacts/" >&2
  for t in "${failed[@]}"; do grep -m3 -E "ERROR|runtime error|terminate|Exception" "$build/fuzz_$t.log" >&2 || true; done
  exit 1
fi
