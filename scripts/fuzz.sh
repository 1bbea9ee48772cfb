#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang) and runs each for N seconds (default 60: the documented
# longer run; CI runs 10), DKF_FUZZ_JOBS of them at a time (default: one per core; each fuzzer is one
# process on one core). The targets are built in the sanitized tree that scripts/test-sanitizers.sh
# uses (build-asan/, scripts/lib/sanitized-tree.sh): after that script only the targets' own files are
# compiled. Seeds come from fuzz/corpus/<target>/ (kept read-only); what the fuzzer finds goes to
# <tree>/corpus/<target>/ and crash inputs to <tree>/artifacts/. Exits 1 if any target crashed,
# leaked, hung or ran out of memory. Usage: scripts/fuzz.sh [seconds] [target ...]
# (DKF_FUZZ_BUILD_DIR picks another tree; DKF_ARCH as for scripts/test-sanitizers.sh.)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift || true
build="${DKF_FUZZ_BUILD_DIR:-$root/build-asan}"
jobs="${DKF_FUZZ_JOBS:-$(nproc)}"
all=(csv_table kitti_csv dkf_csv run_config deep_config profile model kitti_timestamp rtklib_pos rtklib_timetag csv_imu kfgins ubx nmea)
targets=("$@")
((${#targets[@]})) || targets=("${all[@]}")

# shellcheck source=lib/sanitized-tree.sh
source "$root/scripts/lib/sanitized-tree.sh"
dkf_configure_sanitized_tree "$root" "$build"
cmake --build "$build" -j"${DKF_JOBS:-$(nproc)}" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
mkdir -p "$build/artifacts"

# One target's run; its exit status is the fuzzer's. -timeout: one input taking over 10 s is a hang;
# -rss_limit_mb: a parser that allocates without bound.
fuzz_one() {
  local t="$1" work="$build/corpus/$1"
  mkdir -p "$work"
  "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/${t}-" "$work" "$root/fuzz/corpus/$t" \
    >"$build/fuzz_$t.log" 2>&1
}

# Up to $jobs at once; each finished run's status goes to <tree>/fuzz_<target>.status.
running=0
for t in "${targets[@]}"; do
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
  rm -f "$build/fuzz_$t.status"
  (
    rc=0
    fuzz_one "$t" || rc=$?
    echo "$rc" >"$build/fuzz_$t.status"
  ) &
  running=$((running + 1))
done
wait

failed=()
printf '%-16s %8s %12s %s\n' target seconds executions result
for t in "${targets[@]}"; do
  log="$build/fuzz_$t.log"
  if [[ "$(cat "$build/fuzz_$t.status" 2>/dev/null)" == 0 ]]; then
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
