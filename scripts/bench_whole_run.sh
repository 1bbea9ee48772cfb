#!/usr/bin/env bash
# Whole-process timing and peak memory of `dkf ekf` (issue 14's goals: <= 0.28 s and <= 20 MB on
# KITTI 0034 at 100 Hz with every output written, memory independent of the drive's length; issue
# 23's: <= 0.12 s and <= 6 MB, an 8 h drive within 5 % of a 10 min one's RSS, `dkf run` on 2 h
# within 10 %). Where the memory goes: scripts/rss_breakdown.py, docs/results/memory.md.
#
#   scripts/bench_whole_run.sh [N]                 median of N (default 5) runs of the shipped config
#   BASELINE=/path/to/dkf scripts/bench_whole_run.sh [N]
#                                                  the same, alternating with another build (same load)
#   ARGS=--no-study scripts/bench_whole_run.sh [N]  the same with extra arguments to dkf ekf
#   STREAM=1 [BASELINE=...] scripts/bench_whole_run.sh [N]
#                                                  dkf stream's own median latency per epoch (line
#                                                  read to row written) on the simulated 100 Hz
#                                                  hidden_variable_drive1 (180k epochs): the median
#                                                  over N runs of each run's median, and its p99
#   LENGTHS="600 7200" scripts/bench_whole_run.sh  peak RSS on simulated drives of these lengths (s),
#                                                  made with `dkf simulate` (config/sim/city_industrial
#                                                  with the city profile repeated to fill the length,
#                                                  so that the car keeps driving; PARKED=1: the profile
#                                                  once, then the car stands for the rest; RATE=200:
#                                                  the IMU at 200 Hz instead of the config's 100)
#   DEEP=1 LENGTHS="600 7200" scripts/bench_whole_run.sh
#                                                  the same drives through the deep filter, `dkf run`
#                                                  (issue 23: 2 h within 10 % of 10 min), with a model
#                                                  that `dkf train` makes first on the shortest drive
#                                                  (config/experiments/dkf_sim_hidden_variable.yaml's
#                                                  first variant, the fast preset): a memory
#                                                  measurement, not an accuracy one
# Wall time and peak RSS from /usr/bin/time; the load average is printed with each block, as timings on
# a shared machine are only comparable at the same load. DKF (default build/dkf) is the build measured.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
n="${1:-5}"
dkf="${DKF:-build/dkf}"
config="${CONFIG:-config/kitti_0034_100hz.yaml}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

# One run: "<wall s> <peak RSS KiB> <CPU s, user + system>" (the outage study runs on a second
# thread: CPU time can exceed wall time).
one() {
  /usr/bin/time -f "%e %M %U %S" -o "$tmp/time" "$@" >/dev/null
  awk '{print $1, $2, $3 + $4}' "$tmp/time"
}

report() {  # label file
  printf '%-10s wall median %s s (min %s), CPU median %s s, peak RSS median %s KiB over %s runs\n' \
    "$1" "$(cut -d' ' -f1 "$2" | median)" "$(cut -d' ' -f1 "$2" | sort -g | head -1)" \
    "$(cut -d' ' -f3 "$2" | median)" "$(cut -d' ' -f2 "$2" | median)" "$(wc -l <"$2")"
}

# One dkf stream run: "<median us> <p99 us>" from its report on standard error.
stream_one() {
  "$1" stream -c config/sim/ekf/hidden_variable_drive1.yaml <"$tmp/hv1.stream" 2>&1 >/dev/null |
    sed -n 's/.* median \([0-9.]*\) us, p99 \([0-9.]*\) us.*/\1 \2/p'
}

if [[ -n "${STREAM:-}" ]]; then
  "$dkf" simulate --config config/sim/hidden_variable_drive1.yaml --out "$tmp/hv1" >/dev/null
  /usr/bin/python3 tools/dkf_csv_to_stream.py "$tmp/hv1" >"$tmp/hv1.stream"
  echo "dkf stream on hidden_variable_drive1 (100 Hz, $(grep -c '^imu' "$tmp/hv1.stream") epochs); load: $(cut -d' ' -f1-3 /proc/loadavg)"
  : >"$tmp/new"
  : >"$tmp/base"
  for ((i = 0; i < n; i++)); do
    stream_one "$dkf" >>"$tmp/new"
    if [[ -n "${BASELINE:-}" ]]; then stream_one "$BASELINE" >>"$tmp/base"; fi
  done
  for f in new base; do
    [[ -s "$tmp/$f" ]] || continue
    printf '%-10s latency per epoch: median of medians %s us, median p99 %s us over %s runs\n' \
      "$([[ $f == new ]] && echo "$dkf" || echo baseline)" "$(cut -d' ' -f1 "$tmp/$f" | median)" \
      "$(cut -d' ' -f2 "$tmp/$f" | median)" "$(wc -l <"$tmp/$f")"
  done
  echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
elif [[ -z "${LENGTHS:-}" ]]; then
  read -r -a extra <<<"${ARGS:-}"
  echo "dkf ekf -c $config ${ARGS:-} (every output written); load: $(cut -d' ' -f1-3 /proc/loadavg)"
  : >"$tmp/new"
  : >"$tmp/base"
  for ((i = 0; i < n; i++)); do
    one "$dkf" ekf -c "$config" "${extra[@]}" -o "$tmp/out" >>"$tmp/new"
    if [[ -n "${BASELINE:-}" ]]; then one "$BASELINE" ekf -c "$config" "${extra[@]}" -o "$tmp/out_base" >>"$tmp/base"; fi
  done
  report "$dkf" "$tmp/new"
  if [[ -n "${BASELINE:-}" ]]; then report baseline "$tmp/base"; fi
  echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
else
  # The city profile (about 10 minutes) repeated to cover the longest length: a drive that keeps moving.
  longest=$(printf '%s\n' $LENGTHS | sort -g | tail -1)
  reps=$(awk -v l="$longest" 'BEGIN {print int(l / 500) + 1}')
  awk -v reps="$reps" 'BEGIN {seg = 0} seg {body = body $0 "\n"; next} {print} /^segments:/ {seg = 1}
       END {for (i = 0; i < reps; i++) printf "%s", body}' config/profiles/city.yaml >"$tmp/city_long.yaml"
  sed "s|^profile:.*|profile: $tmp/city_long.yaml|; s|^  rate_hz: 100$|  rate_hz: ${RATE:-100}|" \
    config/sim/city_industrial.yaml >"$tmp/sim.yaml"
  sim_config="$tmp/sim.yaml"
  [[ -n "${PARKED:-}" ]] && sim_config=config/sim/city_industrial.yaml
  deep_config=config/experiments/dkf_sim_hidden_variable.yaml
  # Shortest first: the deep filter's model is trained on it.
  read -r -a lengths <<<"$(printf '%s\n' $LENGTHS | sort -g | tr '\n' ' ')"
  shortest=${lengths[0]}
  for len in "${lengths[@]}"; do
    sim="$tmp/sim_$len"
    "$dkf" simulate -c "$sim_config" --duration "$len" -o "$sim" >/dev/null
    if [[ -n "${DEEP:-}" && $len == "$shortest" ]]; then
      "$dkf" train -c "$deep_config" -d "$sim" --format dkf_csv -m "$tmp/deep.model" -q >/dev/null
    fi
    : >"$tmp/len_$len"
    for ((i = 0; i < n; i++)); do
      if [[ -n "${DEEP:-}" ]]; then
        one "$dkf" run -c "$deep_config" -m "$tmp/deep.model" -d "$sim" --format dkf_csv \
          -o "$tmp/out_$len" >>"$tmp/len_$len"
      else
        one "$dkf" ekf -d "$sim" --format dkf_csv -o "$tmp/out_$len" >>"$tmp/len_$len"
      fi
    done
    report "${len}s$([[ -n "${DEEP:-}" ]] && echo ' dkf run')" "$tmp/len_$len"
    rm -rf "$sim" "$tmp/out_$len"
  done
  echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
fi
