#!/usr/bin/env bash
# The learned motion measurements on the MEMS drive (data/rtklibexplorer/drive_0708; docs/motion.md):
# trained on the drive's first part, tested on its last, as the deep filter's experiment splits it.
#   1. dkf ekf with GNSS throughout: a reference with attitude (the drive's RTK track has none); a
#      forward filter, so its states before the split depend on no data after it;
#   2. dkf motion train on [40, 290) s, early stopping on [290, 344) s, targets from that solution;
#   3. dkf motion tune on [40, 290) s (the learned calibration, and the fixed constraint's two sigmas
#      in the same vehicle frame), reported on [290, 344) s;
#   4. the outage study on the test part (outages from 350 s, config/mems_0708_nhc.yaml's study)
#      against the RTK reference: the fixed NHC of the shipped configuration (0.1 m/s, chosen on the
#      training part), the tuned fixed sigmas, the learned sigmas as trained and tuned, and both
#      tuned ones with the IMU error model's factors then tuned on the training part too; and both
#      calibrations tuned instead on the training part's own outage study (dkf motion tune
#      --set experimental.tune_objective=outages, 20 per length inside [70, 290] s, scored on the 20 s and 30 s medians);
#   5. the network trained with AI-IMU's bias augmentation (experimental.train_augment_*), at the
#      configuration's bias sigmas (100 deg/h, 5000 mGal) and four times them, the level chosen by the
#      validation part's loss (the training's own criterion), then tuned and studied as in 3-4;
#   6. the head's lateral and vertical sigma rows trained through the filter (dkf motion tune
#      --set experimental.tune_mode=network, BOBYQA, 400 evaluations) from each learned calibration of 3-4, on its own objective
#      (the training part's IMU-only t_rel, or its outage study).
# Nothing is chosen on the test part. Usage: scripts/motion_mems.sh [OUT] (default results/motion_mems)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
dkf="${DKF:-$root/build/dkf}"
out="${1:-results/motion_mems}"
cfg=config/mems_0708_nhc.yaml
train="@40:290" val="@290:344"
evals="${MOTION_TUNE_EVALUATIONS:-100}"
mkdir -p "$out"
"$dkf" ekf -c "$cfg" --outages none --no-study -o "$out/gnss_reference" >/dev/null
ref="$out/gnss_reference/solution.csv"
"$dkf" motion train -c "$cfg" --train "$train" --val "$val" --reference-solution "$ref" \
  -o "$out/motion.dkfm" --report "$out/train.json" >"$out/train.log"
"$dkf" motion tune -c "$cfg" --model "$out/motion.dkfm" --train "$train" --val "$val" \
  --reference-solution "$ref" --set experimental.tune_evaluations="$evals" -o "$out/motion_tuned.dkfm" \
  --report "$out/tune_learned.json" >"$out/tune_learned.log"
"$dkf" motion tune -c "$cfg" --model "$out/motion.dkfm" --train "$train" --val "$val" \
  --reference-solution "$ref" --set experimental.tune_evaluations="$evals" --set experimental.tune_mode=fixed --set experimental.tune_fixed_start_mps=0.1 \
  -o "$out/fixed_tuned.dkfm" --report "$out/tune_fixed.json" >"$out/tune_fixed.log"
# Then the IMU error model's four factors through the filter, each tuned calibration kept.
for m in motion_tuned fixed_tuned; do
  "$dkf" motion tune -c "$cfg" --model "$out/$m.dkfm" --train "$train" --val "$val" \
    --reference-solution "$ref" --set experimental.tune_evaluations="$evals" --set experimental.tune_mode=filter_noise \
    -o "$out/${m}_noise.dkfm" --report "$out/tune_${m}_noise.json" >"$out/tune_${m}_noise.log"
done
# The outage objective needs outages inside the training part: a copy of the configuration with its
# study: moved there (its data paths made absolute, since they are relative to the file's folder).
sed -e "s#\.\./data/#$root/data/#" \
  -e 's/^study: .*/study: {lengths_s: [10, 20, 30], per_length: 20, first_start_s: 70, last_end_s: 290}/' \
  "$cfg" >"$out/tune_outages.yaml"
"$dkf" motion tune -c "$out/tune_outages.yaml" --model "$out/motion.dkfm" --train "$train" \
  --reference-solution "$ref" --set experimental.tune_evaluations="$evals" --set experimental.tune_objective=outages --set "experimental.tune_objective_lengths_s=[20,30]" \
  -o "$out/motion_outage_tuned.dkfm" --report "$out/tune_learned_outages.json" >"$out/tune_learned_outages.log"
"$dkf" motion tune -c "$out/tune_outages.yaml" --model "$out/motion.dkfm" --train "$train" \
  --reference-solution "$ref" --set experimental.tune_evaluations="$evals" --set experimental.tune_objective=outages --set "experimental.tune_objective_lengths_s=[20,30]" \
  --set experimental.tune_mode=fixed --set experimental.tune_fixed_start_mps=0.1 -o "$out/fixed_outage_tuned.dkfm" --report "$out/tune_fixed_outages.json" \
  >"$out/tune_fixed_outages.log"
# 5. Bias augmentation: level 0 is the network above.
levels=("0.000484814 0.05" "0.001939255 0.2")   # gyro rad/s (100, 400 deg/h), accelerometer m/s^2
for k in 1 2; do
  read -r gb ab <<<"${levels[$((k - 1))]}"
  "$dkf" motion train -c "$cfg" --train "$train" --val "$val" --reference-solution "$ref" \
    --set experimental.train_augment_gyro_bias_radps="$gb" \
    --set experimental.train_augment_acc_bias_mps2="$ab" -o "$out/motion_aug$k.dkfm" \
    --report "$out/train_aug$k.json" >"$out/train_aug$k.log"
done
best_aug=$(/usr/bin/python3 -c "
import json, sys
v = [json.load(open(f))['best_val_loss'] for f in sys.argv[1:]]
print(min(range(len(v)), key=v.__getitem__))" "$out/train.json" "$out/train_aug1.json" "$out/train_aug2.json")
aug_model="$out/motion.dkfm"
[[ $best_aug != 0 ]] && aug_model="$out/motion_aug$best_aug.dkfm"
echo "augmentation level chosen on the validation part: $best_aug" >"$out/augment_choice.txt"
"$dkf" motion tune -c "$cfg" --model "$aug_model" --train "$train" --val "$val" \
  --reference-solution "$ref" --set experimental.tune_evaluations="$evals" -o "$out/motion_aug_tuned.dkfm" \
  --report "$out/tune_learned_aug.json" >"$out/tune_learned_aug.log"
for k in 1 2; do
  "$dkf" motion tune -c "$cfg" --model "$out/motion_aug$k.dkfm" --train "$train" --val "$val" \
    --reference-solution "$ref" --set experimental.tune_evaluations="$evals" -o "$out/motion_aug${k}_tuned.dkfm" \
    --report "$out/tune_learned_aug$k.json" >"$out/tune_learned_aug$k.log"
done
# 6. The network's sigma rows through the filter.
"$dkf" motion tune -c "$cfg" --model "$out/motion_tuned.dkfm" --train "$train" --val "$val" \
  --reference-solution "$ref" --set experimental.tune_mode=network -o "$out/motion_network_tuned.dkfm" \
  --report "$out/tune_network.json" >"$out/tune_network.log"
"$dkf" motion tune -c "$out/tune_outages.yaml" --model "$out/motion_outage_tuned.dkfm" --train "$train" \
  --reference-solution "$ref" --set experimental.tune_mode=network --set experimental.tune_objective=outages --set "experimental.tune_objective_lengths_s=[20,30]" \
  -o "$out/motion_network_outage_tuned.dkfm" --report "$out/tune_network_outages.json" \
  >"$out/tune_network_outages.log"
"$dkf" ekf -c "$cfg" -o "$out/study_fixed_nhc" >/dev/null
"$dkf" ekf -c "$cfg" --nhc 0 -o "$out/study_ekf" >/dev/null
for m in motion fixed_tuned motion_tuned fixed_tuned_noise motion_tuned_noise fixed_outage_tuned motion_outage_tuned \
  motion_aug_tuned motion_aug1_tuned motion_aug2_tuned motion_network_tuned motion_network_outage_tuned; do
  "$dkf" ekf -c "$cfg" --motion-model "$out/$m.dkfm" --motion-use nhc -o "$out/study_$m" >/dev/null
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
from pathlib import Path
out = Path(sys.argv[1])
rows = [("EKF, no constraint", "study_ekf"), ("fixed NHC 0.1 m/s (shipped, chosen on the training part)", "study_fixed_nhc"),
        ("fixed NHC, two sigmas tuned through the filter", "study_fixed_tuned"),
        ("learned sigmas as trained", "study_motion"), ("learned sigmas, tuned through the filter", "study_motion_tuned"),
        ("fixed sigmas tuned, then the IMU noise factors", "study_fixed_tuned_noise"),
        ("learned sigmas tuned, then the IMU noise factors", "study_motion_tuned_noise"),
        ("fixed sigmas tuned on the training part's outages", "study_fixed_outage_tuned"),
        ("learned sigmas tuned on the training part's outages", "study_motion_outage_tuned"),
        ("learned sigmas trained with bias augmentation (level chosen on validation), tuned", "study_motion_aug_tuned"),
        ("  augmentation at the configured bias sigmas, tuned (reported, not chosen)", "study_motion_aug1_tuned"),
        ("  augmentation at four times them, tuned (reported, not chosen)", "study_motion_aug2_tuned"),
        ("learned sigmas tuned, then the network's sigma rows trained through the filter (t_rel)", "study_motion_network_tuned"),
        ("learned sigmas tuned on the outages, then the sigma rows trained on them", "study_motion_network_outage_tuned")]
res = {}
print("| MEMS drive, test part | 10 s median / p95 | 20 s | 30 s |")
print("|---|---|---|---|")
for label, d in rows:
    s = json.loads((out / d / "summary.json").read_text())
    by = {int(x["length_s"]): x for x in s.get("outage_study", [])}
    res[d] = {L: {"median": by[L]["median_horiz_end_m"], "p95": by[L]["p95_horiz_end_m"]} for L in by}
    print(f"| {label} | " + " | ".join(f"{by[L]['median_horiz_end_m']:.2f} / {by[L]['p95_horiz_end_m']:.2f}" if L in by else "–"
                                          for L in (10, 20, 30)) + " |")
for k in ("learned", "fixed", "motion_tuned_noise", "fixed_tuned_noise"):
    t = json.loads((out / f"tune_{k}.json").read_text())
    res[f"tune_{k}"] = {x: t[x] for x in ("best", "filter_noise_factors_best", "train_mean_t_rel_pct_start", "train_mean_t_rel_pct_best",
                                         "val_mean_t_rel_pct_start", "val_mean_t_rel_pct_best", "seconds")}
    print(f"tune {k}: training t_rel {t['train_mean_t_rel_pct_start']:.2f} -> {t['train_mean_t_rel_pct_best']:.2f} %, "
          f"validation {t['val_mean_t_rel_pct_start']:.2f} -> {t['val_mean_t_rel_pct_best']:.2f} %, best {t['best']}, "
          f"noise factors {t['filter_noise_factors_best']}")
t = json.loads((out / "tune_network.json").read_text())
res["tune_network"] = {x: t[x] for x in ("train_mean_t_rel_pct_start", "train_mean_t_rel_pct_best", "val_mean_t_rel_pct_start",
                                        "val_mean_t_rel_pct_best", "seconds", "evaluations")}
print(f"tune network: training t_rel {t['train_mean_t_rel_pct_start']:.2f} -> {t['train_mean_t_rel_pct_best']:.2f} %, "
      f"validation {t['val_mean_t_rel_pct_start']:.2f} -> {t['val_mean_t_rel_pct_best']:.2f} %")
for k in ("learned_outages", "fixed_outages", "network_outages"):
    t = json.loads((out / f"tune_{k}.json").read_text())
    res[f"tune_{k}"] = {x: t[x] for x in ("best", "train_mean_outage_score_m_start", "train_mean_outage_score_m_best", "seconds")}
    print(f"tune {k}: training outage score {t['train_mean_outage_score_m_start']:.2f} -> "
          f"{t['train_mean_outage_score_m_best']:.2f} m, best {t['best']}")
for k in ("", "_aug1", "_aug2"):
    t = json.loads((out / f"train{k}.json").read_text())
    res[f"train{k}"] = {x: t[x] for x in ("best_epoch", "best_val_loss", "augment") if x in t}
    print(f"train{k}: best validation loss {t['best_val_loss']:.4f} at epoch {t['best_epoch']}")
print((out / "augment_choice.txt").read_text().strip())
(out / "mems.json").write_text(json.dumps(res, indent=2) + "\n")
PY
