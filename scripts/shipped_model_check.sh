#!/usr/bin/env bash
# The shipped KITTI car motion models (scripts/ship_motion_model.sh) against the fixed constraint of
# the shipped _nhc configurations, and on the MEMS drive; writes docs/results/shipped_motion_model.json.
# Decision rule, fixed before running: a config/kitti_0034_<rate>hz_nhc.yaml uses the model only if,
# on the validation drive 2011_10_03_drive_0047 run with that configuration, the model lowers the
# outage study's score (the mean of its 30 s and 60 s medians where the drive has them, as
# scripts/motion_loo.sh scores the study). Drive 0034 is one of the models' eight training drives:
# its figures are in-sample and decide nothing. The MEMS drive (another IMU, another car) is out of
# domain: reported, never chosen on.
# Usage: scripts/shipped_model_check.sh [--work results/shipped_model_check] [--out FILE.json]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
dkf="${DKF:-$root/build/dkf}"
work=results/shipped_model_check out=docs/results/shipped_motion_model.json
while (($#)); do
  case $1 in
    --work) work=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "shipped_model_check.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$work"
path_of() {  # rate drive
  if [[ $1 == 100 ]]; then echo "data/kitti/extract_100hz/$2_extract.csv"; else echo "data/kitti/raw_sync/$2_oxts"; fi
}
# The fixed constraint: the configuration without its motion: section (where it has one).
without_motion() {
  /usr/bin/python3 -c "
import re, sys
print(re.sub(r'(?ms)^motion:.*?(?=^\\S|\\Z)', '', open(sys.argv[1]).read()), end='')" "$1"
}
for rate in 100 10; do
  cfg=config/kitti_0034_${rate}hz_nhc.yaml fixed="$work/kitti_0034_${rate}hz_nhc_fixed.yaml"
  without_motion "$cfg" >"$fixed"
  for drive in 2011_10_03_drive_0047 2011_10_03_drive_0034; do
    d=$(path_of "$rate" "$drive")
    "$dkf" ekf -c "$fixed" -d "$d" -o "$work/${rate}hz_${drive}_fixed" >/dev/null
    "$dkf" ekf -c "$cfg" -d "$d" --motion-model "kitti_car_${rate}hz" -o "$work/${rate}hz_${drive}_learned" >/dev/null
    "$dkf" ekf -c "$fixed" -d "$d" --imu-only --no-study -o "$work/${rate}hz_${drive}_imu_fixed" >/dev/null
    "$dkf" ekf -c "$cfg" -d "$d" --imu-only --no-study --motion-model "kitti_car_${rate}hz" \
      -o "$work/${rate}hz_${drive}_imu_learned" >/dev/null
  done
done
"$dkf" ekf -c config/mems_0708_nhc.yaml -o "$work/mems_fixed" >/dev/null
# The MEMS drive is 100 Hz: the rate check passes, and the specific-force check sees the IMU after
# the alignment turned it into the car (align.mounting: estimate).
if "$dkf" ekf -c config/mems_0708_nhc.yaml --motion-model kitti_car_100hz -o "$work/mems_learned" \
  >"$work/mems_learned.log" 2>&1; then :; else echo "MEMS drive refused: $(tail -1 "$work/mems_learned.log")"; fi
# The checks on real data: the MEMS IMU sits upside down and backwards in its car; taken as it is
# (no alignment into the vehicle frame), or with its accelerometer's g read as m/s^2, it is refused.
"$dkf" ekf -c config/mems_0708_nhc.yaml --motion-model kitti_car_100hz --set align.mounting=given \
  --set "align.mounting_rpy_deg=[0,0,0]" --no-study --outages none -o "$work/mems_unaligned" \
  >"$work/mems_unaligned.log" 2>&1 || true
"$dkf" ekf -c config/mems_0708_nhc.yaml --motion-model kitti_car_100hz --set data.imu.csv.accel_unit=mps2 \
  --no-study --outages none -o "$work/mems_units" >"$work/mems_units.log" 2>&1 || true
# What a user of another sensor is told to do: train a model on their own drive (as
# scripts/motion_mems.sh: training [40, 290) s, early stopping on [290, 344) s, targets from a
# GNSS-aided run, as the RTK reference has no attitude), then tune it there; studied on the test part.
mcfg=config/mems_0708_nhc.yaml ref="$work/mems_gnss_reference/solution.csv"
"$dkf" ekf -c "$mcfg" --outages none --no-study -o "$work/mems_gnss_reference" >/dev/null
"$dkf" motion train -c "$mcfg" --train @40:290 --val @290:344 --reference-solution "$ref" \
  -o "$work/mems_own.dkfm" --report "$work/mems_own_train.json" >"$work/mems_own_train.log"
"$dkf" motion tune -c "$mcfg" --model "$work/mems_own.dkfm" --train @40:290 --val @290:344 \
  --reference-solution "$ref" --set experimental.tune_evaluations=100 -o "$work/mems_own_tuned.dkfm" \
  --report "$work/mems_own_tune.json" >"$work/mems_own_tune.log"
"$dkf" ekf -c "$mcfg" --motion-model "$work/mems_own.dkfm" -o "$work/mems_own" >/dev/null
"$dkf" ekf -c "$mcfg" --motion-model "$work/mems_own_tuned.dkfm" -o "$work/mems_own_tuned" >/dev/null
/usr/bin/python3 - "$work" "$out" <<'PY'
import json, os, sys
work, out = sys.argv[1], sys.argv[2]
def summary(name):
    p = os.path.join(work, name, "summary.json")
    return json.load(open(p)) if os.path.exists(p) else None
def study(s):
    return {int(x["length_s"]): {"median_m": x["median_horiz_end_m"], "p95_m": x.get("p95_horiz_end_m")}
            for x in s.get("outage_study", [])} if s else None
def score(st):
    v = [st[L]["median_m"] for L in (30, 60) if L in st and st[L]["median_m"] is not None]
    return sum(v) / len(v) if v else None
res = {"rule": "use the model in config/kitti_0034_<rate>hz_nhc.yaml only if it lowers the "
               "validation drive 2011_10_03_drive_0047's outage score (mean of the 30 s and 60 s medians "
               "present) with that configuration", "kitti": {}, "mems_0708": {}}
for rate in (100, 10):
    for drive in ("2011_10_03_drive_0047", "2011_10_03_drive_0034"):
        r = {"role": "validation" if drive.endswith("0047") else "training drive (in-sample)"}
        for v in ("fixed", "learned"):
            st = study(summary(f"{rate}hz_{drive}_{v}"))
            imu = summary(f"{rate}hz_{drive}_imu_{v}")
            r[v] = {"study": st, "study_score_m": score(st) if st else None,
                    "imu_only_t_rel_pct": imu["odometry"]["t_rel_pct"] if imu else None}
        if drive.endswith("0047"):
            r["model_used_in_config"] = (r["learned"]["study_score_m"] is not None and
                                         r["learned"]["study_score_m"] < r["fixed"]["study_score_m"])
        res["kitti"][f"{rate}hz_{drive}"] = r
for v in ("fixed", "learned", "own", "own_tuned"):
    res["mems_0708"][v] = {"study": study(summary(f"mems_{v}"))}
res["mems_0708"]["variants"] = {"fixed": "config/mems_0708_nhc.yaml (fixed NHC)",
                                "learned": "the shipped kitti_car_100hz",
                                "own": "a model trained on the drive's [40, 290) s",
                                "own_tuned": "the same, tuned through the filter on [40, 290) s"}
if not res["mems_0708"]["learned"]["study"]:
    res["mems_0708"]["learned"]["refused"] = open(os.path.join(work, "mems_learned.log")).read().strip().splitlines()[-1]
def refusal(name):
    lines = [l for l in open(os.path.join(work, name + ".log")) if l.startswith("dkf: error:")]
    return lines[-1].strip() if lines else None
res["mems_0708"]["refused_unaligned"] = refusal("mems_unaligned")
res["mems_0708"]["refused_accel_unit_mps2"] = refusal("mems_units")
json.dump(res, open(out, "w"), indent=1)
print(json.dumps(res, indent=1))
PY
