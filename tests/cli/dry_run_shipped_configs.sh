#!/usr/bin/env bash
# Every shipped configuration (config/**/*.yaml) run by the command that reads it, as a user runs it
# from the source folder: `dkf ekf --no-study` for the run configurations (config/experiments/ too:
# their EKF part; the deep filter's training is left to its own tests), `dkf simulate --duration 60`
# for config/sim/ (but config/sim/ekf/), and each motion profile (config/profiles/) through a sim
# configuration that names it. A run configuration that reads a simulated drive (data.path
# results/sim/NAME, which `dkf simulate -c config/sim/NAME.yaml` writes) reads the 60 s simulated
# here. Each must exit 0 and write its main file. Usage: SCRIPT DKF SOURCE_DIR
set -euo pipefail
dkf="$(realpath "$1")"
cd "$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failed=0
run() {  # name, file that must exist afterwards, command...
  local name="$1" out="$2"
  shift 2
  if ! "$@" >"$tmp/log" 2>&1 || [[ ! -s "$out" ]]; then
    echo "FAILED: $name: $*"
    tail -n 20 "$tmp/log"
    failed=1
  fi
}
count=0
configs=()
while IFS= read -r c; do configs+=("$c"); done < <(find config -name '*.yaml' | sort)
# The simulations first: the run configurations of simulated drives read them.
for c in "${configs[@]}"; do
  [[ "$c" == config/sim/* && "$c" != config/sim/ekf/* ]] || continue
  count=$((count + 1))
  run "$c" "$tmp/sim/$(basename "$c" .yaml)/imu.csv" \
    "$dkf" simulate -c "$c" --duration 60 -o "$tmp/sim/$(basename "$c" .yaml)"
done
for c in "${configs[@]}"; do
  [[ "$c" == config/sim/* && "$c" != config/sim/ekf/* ]] && continue
  count=$((count + 1))
  out="$tmp/out/${c//\//_}"
  case "$c" in
    config/profiles/*)
      name="$(basename "$c")"
      if ! grep -lq "^profile: \.\./profiles/$name\$" config/sim/*.yaml; then
        echo "FAILED: $c: no configuration under config/sim/ runs this profile"
        failed=1
      fi
      ;;
    *)
      data=()
      sim="$(sed -n 's|^  path: results/sim/\([A-Za-z0-9_]*\)$|\1|p' "$c")"
      [[ -n "$sim" ]] && data=(-d "$tmp/sim/$sim")
      run "$c" "$out/summary.json" "$dkf" ekf -c "$c" --no-study -o "$out" "${data[@]}"
      ;;
  esac
done
echo "$count shipped configurations"
# As many as tests/io/test_config.cpp loads (Config.EveryShippedConfigurationLoads).
if ((count < 32)); then
  echo "FAILED: only $count configurations found under config/"
  failed=1
fi
exit "$failed"
