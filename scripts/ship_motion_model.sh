#!/usr/bin/env bash
# Trains the shipped KITTI car motion models (models/kitti_car_<rate>hz.dkfm, model card beside it)
# in one command, deterministically (fixed seed; the same build gives the same file).
# Data: the nine KITTI drives of data/kitti, with the validation rule of scripts/motion_loo.sh: one
# drive validates (early stopping, the network's size, the tuning's keep-or-not), the others train.
# The validation drive is 2011_10_03_drive_0047 (the one the fold testing 0042 validated on); the
# eight others train. There is no test drive: held-out figures are the leave-one-out sweep's
# (docs/results/motion_loo*.json), which used the same recipe per fold.
#   1. dkf motion train on the eight for each candidate network, early stopping on 0047; the one
#      with the lowest validation loss is kept (as motion_loo.sh);
#   2. dkf motion tune (the lateral/vertical sigma calibration through the filter, on the eight
#      training drives' IMU-only t_rel; 0047 only reported);
#   3. on 0047, IMU-only t_rel of the model as trained and as tuned: the lower one ships.
# Usage: scripts/ship_motion_model.sh [--rates "100 10"] [--work results/ship_model] [--out models]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
dkf="${DKF:-$root/build/dkf}"
drives=(2011_09_30_drive_0016 2011_09_30_drive_0018 2011_09_30_drive_0020 2011_09_30_drive_0027
        2011_09_30_drive_0034 2011_10_03_drive_0027 2011_10_03_drive_0034 2011_10_03_drive_0042
        2011_10_03_drive_0047)
val=2011_10_03_drive_0047
nets=("32:5:1,32:5:3" "32:5:1,32:5:3,32:5:9")   # as scripts/motion_loo.sh
seed=1
epochs=30
tune_evals=60                                   # as scripts/motion_loo.sh

path_of() {  # rate drive
  if [[ $1 == 100 ]]; then echo "data/kitti/extract_100hz/$2_extract.csv"; else echo "data/kitti/raw_sync/$2_oxts"; fi
}
less() { /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$1" "$2"; }
t_rel_of() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['odometry']['t_rel_pct'])" "$1"; }

ship_rate() {
  local rate=$1 work=$2 out=$3
  local cfg="config/motion/kitti_${rate}hz.yaml" dir="$work/${rate}hz" name="kitti_car_${rate}hz"
  mkdir -p "$dir" "$out"
  local train_args=()
  for d in "${drives[@]}"; do [[ $d == "$val" ]] || train_args+=(--train "$(path_of "$rate" "$d")"); done
  local t0=$SECONDS best_net="" best_loss=""
  for ((c = 0; c < ${#nets[@]}; ++c)); do
    "$dkf" motion train -c "$cfg" "${train_args[@]}" --val "$(path_of "$rate" "$val")" \
      --layers "${nets[$c]}" --seed "$seed" --epochs "$epochs" -o "$dir/motion_$c.dkfm" \
      --report "$dir/train_$c.json" >"$dir/train_$c.log"
    local l; l=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['best_val_loss'])" "$dir/train_$c.json")
    if [[ -z $best_loss ]] || less "$l" "$best_loss"; then best_net=$c best_loss=$l; fi
  done
  cp "$dir/motion_$best_net.dkfm" "$dir/motion.dkfm"
  local train_s=$((SECONDS - t0)) t1=$SECONDS
  "$dkf" motion tune -c "$cfg" --model "$dir/motion.dkfm" "${train_args[@]}" --val "$(path_of "$rate" "$val")" \
    --set experimental.tune_evaluations="$tune_evals" -o "$dir/motion_tuned.dkfm" --report "$dir/tune.json" >"$dir/tune.log"
  local tune_s=$((SECONDS - t1))
  local kept="" kept_t=""
  for m in motion motion_tuned; do
    "$dkf" ekf -c "$cfg" -d "$(path_of "$rate" "$val")" --imu-only --motion-model "$dir/$m.dkfm" \
      --motion-use nhc -o "$dir/val_$m" >/dev/null
    local t; t=$(t_rel_of "$dir/val_$m/summary.json")
    echo "$rate Hz: $m on $val: IMU-only t_rel $t %"
    if [[ -z $kept_t ]] || less "$t" "$kept_t"; then kept=$m kept_t=$t; fi
  done
  cp "$dir/$kept.dkfm" "$out/$name.dkfm"
  echo "{\"model\": \"$name\", \"rate_hz\": $rate, \"val\": \"$val\", \"net\": \"${nets[$best_net]}\", \"best_val_loss\": $best_loss, \"kept\": \"$kept\", \"val_t_rel_pct\": $kept_t, \"seed\": $seed, \"train_wall_s\": $train_s, \"tune_wall_s\": $tune_s}" >"$dir/ship.json"
  echo "$rate Hz: $out/$name.dkfm ($kept, net ${nets[$best_net]}, training ${train_s} s, tuning ${tune_s} s)"
}

rates="100 10" work=results/ship_model out=models
while (($#)); do
  case $1 in
    --rates) rates=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "ship_motion_model.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -x $dkf ]] || { echo "ship_motion_model.sh: $dkf not built (scripts/setup.sh)" >&2; exit 2; }
for r in $rates; do ship_rate "$r" "$work" "$out"; done
