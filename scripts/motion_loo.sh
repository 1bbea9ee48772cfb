#!/usr/bin/env bash
# Leave-one-drive-out evaluation of the learned motion measurements (docs/motion.md) on the nine
# KITTI drives in data/kitti, at 100 Hz (extract streams) and 10 Hz (sync folders).
# Per fold (test drive d): the next drive in the list (cyclically) validates, the other seven train.
#   1. dkf motion train on the seven, early stopping on the validation drive;
#   2. the fixed non-holonomic sigma chosen on the validation drive (IMU-only t_rel, grid below);
#   3. on the test drive: IMU-only dead reckoning (fixed NHC; learned, and its ablations) and the
#      outage study with GNSS (EKF without constraint, fixed NHC, learned).
# Nothing is chosen on the test drive. Folds are independent processes: run through GNU parallel
# when it is installed, serially otherwise. Then tools/motion_loo_merge.py merges the folds.
# Usage: scripts/motion_loo.sh [--rates "100 10"] [--jobs N] [--out results/motion_loo]
#        scripts/motion_loo.sh --fold RATE INDEX OUT   (one fold; what the driver runs)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
dkf="${DKF:-$root/build/dkf}"
drives=(2011_09_30_drive_0016 2011_09_30_drive_0018 2011_09_30_drive_0020 2011_09_30_drive_0027
        2011_09_30_drive_0034 2011_10_03_drive_0027 2011_10_03_drive_0034 2011_10_03_drive_0042
        2011_10_03_drive_0047)
nhc_grid=(0.03 0.1 0.3 1.0)
epochs="${MOTION_EPOCHS:-30}"

path_of() {  # rate drive
  if [[ $1 == 100 ]]; then echo "data/kitti/extract_100hz/$2_extract.csv"; else echo "data/kitti/raw_sync/$2_oxts"; fi
}
t_rel_of() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['odometry']['t_rel_pct'])" "$1"; }

run_fold() {
  local rate=$1 i=$2 out=$3
  local n=${#drives[@]} cfg="config/motion/kitti_${rate}hz.yaml"
  local test=${drives[$i]} val=${drives[$(((i + 1) % n))]}
  local dir="$out/${rate}hz/$test"
  mkdir -p "$dir"
  local train_args=()
  for ((k = 0; k < n; ++k)); do
    [[ $k == "$i" || $k == $(((i + 1) % n)) ]] && continue
    train_args+=(--train "$(path_of "$rate" "${drives[$k]}")")
  done
  local t0=$SECONDS
  "$dkf" motion train -c "$cfg" "${train_args[@]}" --val "$(path_of "$rate" "$val")" \
    -o "$dir/motion.dkfm" --report "$dir/train.json" --epochs "$epochs" >"$dir/train.log"
  local train_s=$((SECONDS - t0))
  # The fixed constraint's sigma, chosen on the validation drive.
  local best="" best_t=""
  for s in "${nhc_grid[@]}"; do
    "$dkf" ekf -c "$cfg" -d "$(path_of "$rate" "$val")" --imu-only --nhc "$s" -o "$dir/val_nhc_$s" >/dev/null
    local t; t=$(t_rel_of "$dir/val_nhc_$s/summary.json")
    if [[ -z $best_t ]] || /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$t" "$best_t"; then
      best=$s best_t=$t
    fi
  done
  echo "{\"test\": \"$test\", \"val\": \"$val\", \"rate_hz\": $rate, \"nhc_sigma_mps\": $best, \"val_t_rel_pct\": $best_t, \"train_wall_s\": $train_s}" >"$dir/fold.json"
  local data; data=$(path_of "$rate" "$test")
  # IMU only (dead reckoning from the reference's first state).
  "$dkf" ekf -c "$cfg" -d "$data" --imu-only --nhc "$best" -o "$dir/imu_fixed_nhc" >/dev/null
  "$dkf" ekf -c "$cfg" -d "$data" --imu-only --nhc 0 -o "$dir/imu_free" >/dev/null
  for use in nhc speed nhc,speed nhc,speed,stops; do
    "$dkf" ekf -c "$cfg" -d "$data" --imu-only --motion-model "$dir/motion.dkfm" --motion-use "$use" \
      -o "$dir/imu_learned_${use//,/_}" >/dev/null
  done
  # The outage study with GNSS.
  "$dkf" ekf -c "$cfg" -d "$data" --nhc 0 -o "$dir/study_ekf" >/dev/null
  "$dkf" ekf -c "$cfg" -d "$data" --nhc "$best" -o "$dir/study_fixed_nhc" >/dev/null
  "$dkf" ekf -c "$cfg" -d "$data" --motion-model "$dir/motion.dkfm" --motion-use nhc,speed,stops \
    -o "$dir/study_learned" >/dev/null
  echo "fold ${rate} Hz $test done (training ${train_s} s, fixed sigma $best m/s)"
}

if [[ ${1:-} == --fold ]]; then
  run_fold "$2" "$3" "$4"
  exit 0
fi

rates="100 10" jobs=2 out=results/motion_loo
while (($#)); do
  case $1 in
    --rates) rates=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "motion_loo.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -x $dkf ]] || { echo "motion_loo.sh: $dkf not built (scripts/setup.sh)" >&2; exit 2; }
mkdir -p "$out"
t0=$SECONDS
folds=()
for r in $rates; do for ((i = 0; i < ${#drives[@]}; ++i)); do folds+=("$r $i"); done; done
if command -v parallel >/dev/null; then
  printf '%s\n' "${folds[@]}" | parallel -j "$jobs" --colsep ' ' "$0" --fold {1} {2} "$out"
else
  echo "motion_loo.sh: GNU parallel not installed (apt-get install parallel): running the folds serially"
  for f in "${folds[@]}"; do "$0" --fold $f "$out"; done
fi
echo "{\"wall_s\": $((SECONDS - t0)), \"jobs\": $jobs}" >"$out/sweep.json"
/usr/bin/python3 tools/motion_loo_merge.py "$out"
