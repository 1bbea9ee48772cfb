#!/usr/bin/env bash
# Leave-one-drive-out evaluation of the learned motion measurements (docs/motion.md) on the nine
# KITTI drives in data/kitti, at 100 Hz (extract streams) and 10 Hz (sync folders).
# Per fold (test drive d): the next drive in the list (cyclically) validates, the other seven train.
#   1. dkf motion train on the seven for each candidate network (below), early stopping on the
#      validation drive; the candidate with the lowest validation loss is kept;
#   2. on the validation drive (IMU-only t_rel): the fixed non-holonomic sigma (grid below) and the
#      learned speed's sigma scale (grid below);
#   3. through the filter, on the seven training drives' IMU-only t_rel (dkf motion tune): the
#      learned sigmas' calibration, and as its baseline the fixed constraint's two sigmas in the same
#      vehicle frame (started from the validation choice); then, each of the two kept, the four
#      factors of the filter's IMU error model (--set experimental.tune_mode=filter_noise; MOTION_TUNE_NOISE=0 skips);
#      and per tuned variant, the consider update for the study chosen on the validation drive;
#   4. on the test drive: IMU-only dead reckoning (fixed NHC; learned, and its ablations; both
#      tuned) and the outage study with GNSS (EKF without constraint, fixed NHC, learned, both tuned).
# Nothing is chosen on the test drive. Folds are independent processes: run through GNU parallel
# when it is installed, serially otherwise. Then tools/motion_loo_merge.py merges the folds.
# Usage: scripts/motion_loo.sh [--rates "100 10"] [--jobs N] [--out results/motion_loo]
#        (MOTION_TRAIN_ARGS: more options for dkf motion train, e.g.
#         "--set experimental.train_estimate_lever=true";
#         MOTION_TARGETS=filter: targets from the GNSS-aided EKF's solution of each drive)
#        scripts/motion_loo.sh --fold RATE INDEX OUT   (one fold; what the driver runs)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
dkf="${DKF:-$root/build/dkf}"
drives=(2011_09_30_drive_0016 2011_09_30_drive_0018 2011_09_30_drive_0020 2011_09_30_drive_0027
        2011_09_30_drive_0034 2011_10_03_drive_0027 2011_10_03_drive_0034 2011_10_03_drive_0042
        2011_10_03_drive_0047)
nhc_grid=(0.03 0.1 0.3 1.0)
nets=("32:5:1,32:5:3" "32:5:1,32:5:3,32:5:9")   # AI-IMU's (receptive field 17) and one more dilated layer (53)
speed_scales=(1 3)
epochs="${MOTION_EPOCHS:-30}"
tune_evals="${MOTION_TUNE_EVALUATIONS:-60}"
# e.g. "--set experimental.train_estimate_attitude_lead=true" (an ablation)
read -r -a train_extra <<<"${MOTION_TRAIN_ARGS:-}"

path_of() {  # rate drive
  if [[ $1 == 100 ]]; then echo "data/kitti/extract_100hz/$2_extract.csv"; else echo "data/kitti/raw_sync/$2_oxts"; fi
}
less() { /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$1" "$2"; }
# The mean of a run's 30 s and 60 s outage-study medians (only the 30 s one where the drive has no 60 s).
study_score() {
  /usr/bin/python3 -c "
import json, sys
m = {int(x['length_s']): x['median_horiz_end_m'] for x in json.load(open(sys.argv[1]))['outage_study']}
v = [m[L] for L in (30, 60) if m.get(L) is not None]
print(sum(v) / len(v) if v else 'nan')" "$1"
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
  # MOTION_TARGETS=filter: each training and validation drive's targets from the GNSS-aided EKF's own
  # solution of it (GNSS throughout, no constraint) instead of its reference (an ablation).
  local target_args=()
  if [[ ${MOTION_TARGETS:-reference} == filter ]]; then
    for ((k = 0; k < n; ++k)); do
      [[ $k == "$i" ]] && continue
      "$dkf" ekf -c "$cfg" -d "$(path_of "$rate" "${drives[$k]}")" --nhc 0 --outages none --no-study \
        -o "$dir/target_${drives[$k]}" >/dev/null
    done
    for ((k = 0; k < n; ++k)); do
      [[ $k == "$i" || $k == $(((i + 1) % n)) ]] && continue
      target_args+=(--train-target "$dir/target_${drives[$k]}/solution.csv")
    done
    target_args+=(--val-target "$dir/target_$val/solution.csv")
  fi
  local t0=$SECONDS best_net="" best_loss=""
  for ((c = 0; c < ${#nets[@]}; ++c)); do
    "$dkf" motion train -c "$cfg" "${train_args[@]}" --val "$(path_of "$rate" "$val")" \
      --layers "${nets[$c]}" -o "$dir/motion_$c.dkfm" --report "$dir/train_$c.json" \
      --epochs "$epochs" "${train_extra[@]}" "${target_args[@]}" >"$dir/train_$c.log"
    local l; l=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['best_val_loss'])" "$dir/train_$c.json")
    if [[ -z $best_loss ]] || less "$l" "$best_loss"; then best_net=$c best_loss=$l; fi
  done
  cp "$dir/motion_$best_net.dkfm" "$dir/motion.dkfm"
  cp "$dir/train_$best_net.json" "$dir/train.json"
  local train_s=$((SECONDS - t0))
  # The fixed constraint's sigma and the learned speed's scale, chosen on the validation drive.
  local best="" best_t=""
  for s in "${nhc_grid[@]}"; do
    "$dkf" ekf -c "$cfg" -d "$(path_of "$rate" "$val")" --imu-only --nhc "$s" -o "$dir/val_nhc_$s" >/dev/null
    local t; t=$(t_rel_of "$dir/val_nhc_$s/summary.json")
    if [[ -z $best_t ]] || less "$t" "$best_t"; then best=$s best_t=$t; fi
  done
  # The same constraint in the vehicle frame the model was trained in (its sigma chosen likewise).
  local bestv="" bestv_t=""
  for s in "${nhc_grid[@]}"; do
    "$dkf" ekf -c "$cfg" -d "$(path_of "$rate" "$val")" --imu-only --nhc "$s" --set experimental.nhc_frame="$dir/motion.dkfm" \
      -o "$dir/val_nhcv_$s" >/dev/null
    local t; t=$(t_rel_of "$dir/val_nhcv_$s/summary.json")
    if [[ -z $bestv_t ]] || less "$t" "$bestv_t"; then bestv=$s bestv_t=$t; fi
  done
  # The learned variant for the study: with or without the learned speed, and its sigma scale.
  local choice="" choice_t="" scale=1 use_chosen=""
  for cand in "nhc,stops 1" "nhc,speed,stops 1" "nhc,speed,stops 3"; do
    local u=${cand% *} k=${cand#* }
    "$dkf" ekf -c "$cfg" -d "$(path_of "$rate" "$val")" --imu-only --motion-model "$dir/motion.dkfm" \
      --motion-use "$u" --set motion.speed_sigma_scale="$k" -o "$dir/val_learned" >/dev/null
    local t; t=$(t_rel_of "$dir/val_learned/summary.json")
    if [[ -z $choice_t ]] || less "$t" "$choice_t"; then choice_t=$t use_chosen=$u scale=$k; fi
  done
  # Through the filter on the training drives (the validation drive is only reported).
  local t1=$SECONDS
  "$dkf" motion tune -c "$cfg" --model "$dir/motion.dkfm" "${train_args[@]}" --val "$(path_of "$rate" "$val")" \
    --set experimental.tune_evaluations="$tune_evals" -o "$dir/motion_tuned.dkfm" --report "$dir/tune_learned.json" >"$dir/tune_learned.log"
  "$dkf" motion tune -c "$cfg" --model "$dir/motion.dkfm" "${train_args[@]}" --val "$(path_of "$rate" "$val")" \
    --set experimental.tune_evaluations="$tune_evals" --set experimental.tune_mode=fixed --set experimental.tune_fixed_start_mps="$bestv" -o "$dir/fixed_tuned.dkfm" \
    --report "$dir/tune_fixed.json" >"$dir/tune_fixed.log"
  # Then the IMU error model's four factors through the filter, with each tuned calibration kept (as
  # AI-IMU learns global factors of its process and initial covariances); MOTION_TUNE_NOISE=0 skips.
  local noise_variants=()
  if [[ ${MOTION_TUNE_NOISE:-1} == 1 ]]; then
    for tuned in motion_tuned fixed_tuned; do
      "$dkf" motion tune -c "$cfg" --model "$dir/$tuned.dkfm" "${train_args[@]}" --val "$(path_of "$rate" "$val")" \
        --set experimental.tune_evaluations="$tune_evals" --set experimental.tune_mode=filter_noise -o "$dir/${tuned}_noise.dkfm" \
        --report "$dir/tune_${tuned}_noise.json" >"$dir/tune_${tuned}_noise.log"
      noise_variants+=("${tuned}_noise")
    done
  fi
  local tune_s=$((SECONDS - t1))
  # The consider update (the constraint leaves the position: experimental.motion_corrects_position) in the outage
  # study, chosen per tuned variant on the validation drive: on where it lowers the mean of the
  # validation drive's 30 s and 60 s medians.
  local consider=()
  for tuned in motion_tuned fixed_tuned; do
    "$dkf" ekf -c "$cfg" -d "$(path_of "$rate" "$val")" --motion-model "$dir/$tuned.dkfm" --motion-use nhc \
      -o "$dir/val_study_${tuned}_0" >/dev/null
    "$dkf" ekf -c "$cfg" -d "$(path_of "$rate" "$val")" --motion-model "$dir/$tuned.dkfm" --motion-use nhc \
      --set experimental.motion_corrects_position=false -o "$dir/val_study_${tuned}_1" >/dev/null
    local c0 c1
    c0=$(study_score "$dir/val_study_${tuned}_0/summary.json")
    c1=$(study_score "$dir/val_study_${tuned}_1/summary.json")
    if less "$c1" "$c0"; then consider+=("$tuned:1"); else consider+=("$tuned:0"); fi
  done
  echo "{\"test\": \"$test\", \"val\": \"$val\", \"rate_hz\": $rate, \"nhc_sigma_mps\": $best, \"nhc_vframe_sigma_mps\": $bestv, \"val_t_rel_pct\": $best_t, \"net\": \"${nets[$best_net]}\", \"learned_use\": \"$use_chosen\", \"speed_sigma_scale\": $scale, \"val_learned_t_rel_pct\": $choice_t, \"train_wall_s\": $train_s, \"tune_wall_s\": $tune_s, \"study_consider\": \"${consider[*]}\"}" >"$dir/fold.json"
  local data; data=$(path_of "$rate" "$test")
  # IMU only (dead reckoning from the reference's first state).
  "$dkf" ekf -c "$cfg" -d "$data" --imu-only --nhc "$best" -o "$dir/imu_fixed_nhc" >/dev/null
  "$dkf" ekf -c "$cfg" -d "$data" --imu-only --nhc "$bestv" --set experimental.nhc_frame="$dir/motion.dkfm" \
    -o "$dir/imu_fixed_nhc_vframe" >/dev/null
  "$dkf" ekf -c "$cfg" -d "$data" --imu-only --nhc 0 -o "$dir/imu_free" >/dev/null
  for use in nhc speed nhc,speed nhc,speed,stops; do
    "$dkf" ekf -c "$cfg" -d "$data" --imu-only --motion-model "$dir/motion.dkfm" --motion-use "$use" \
      --set motion.speed_sigma_scale="$scale" -o "$dir/imu_learned_${use//,/_}" >/dev/null
  done
  for tuned in motion_tuned fixed_tuned "${noise_variants[@]}"; do
    "$dkf" ekf -c "$cfg" -d "$data" --imu-only --motion-model "$dir/$tuned.dkfm" --motion-use nhc \
      -o "$dir/imu_$tuned" >/dev/null
  done
  # The outage study with GNSS.
  "$dkf" ekf -c "$cfg" -d "$data" --nhc 0 -o "$dir/study_ekf" >/dev/null
  "$dkf" ekf -c "$cfg" -d "$data" --nhc "$best" -o "$dir/study_fixed_nhc" >/dev/null
  "$dkf" ekf -c "$cfg" -d "$data" --nhc "$bestv" --set experimental.nhc_frame="$dir/motion.dkfm" \
    -o "$dir/study_fixed_nhc_vframe" >/dev/null
  "$dkf" ekf -c "$cfg" -d "$data" --imu-only --motion-model "$dir/motion.dkfm" --motion-use "$use_chosen" \
    --set motion.speed_sigma_scale="$scale" -o "$dir/imu_learned_chosen" >/dev/null
  "$dkf" ekf -c "$cfg" -d "$data" --motion-model "$dir/motion.dkfm" --motion-use "$use_chosen" \
    --set motion.speed_sigma_scale="$scale" -o "$dir/study_learned" >/dev/null
  for tuned in motion_tuned fixed_tuned "${noise_variants[@]}"; do
    "$dkf" ekf -c "$cfg" -d "$data" --motion-model "$dir/$tuned.dkfm" --motion-use nhc -o "$dir/study_$tuned" >/dev/null
  done
  # With the consider update (fold.json's study_consider says where the validation drive chose it).
  for tuned in motion_tuned fixed_tuned; do
    "$dkf" ekf -c "$cfg" -d "$data" --motion-model "$dir/$tuned.dkfm" --motion-use nhc --set experimental.motion_corrects_position=false \
      -o "$dir/study_${tuned}_consider" >/dev/null
  done
  rm -rf "$dir"/val_* "$dir"/target_*  # keep the fold's folder small: fold.json holds what was chosen
  echo "fold ${rate} Hz $test done (training ${train_s} s, net ${nets[$best_net]}, fixed sigma $best m/s, learned $use_chosen x$scale)"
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
