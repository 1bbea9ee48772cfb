#!/usr/bin/env bash
# GNSS innovation consistency (docs/gnss-integrity.md): runs `dkf ekf` with GNSS throughout (no outages,
# no study) on the 9 KITTI drives at 100 Hz and 10 Hz and on the MEMS drive, with the shipped configurations
# and any extra options given (e.g. --set filter.innovation_gate_chi2=0), and prints each run's GNSS NIS statistics and rejection
# counts from its summary.json, as a table and as results/gnss_nis/<tag>.json.
# Usage: scripts/gnss_nis.sh TAG [dkf ekf options...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
tag="${1:?usage: scripts/gnss_nis.sh TAG [dkf ekf options...]}"
shift
out="results/gnss_nis/$tag"
mkdir -p "$out"
drives=(2011_09_30_drive_0016 2011_09_30_drive_0018 2011_09_30_drive_0020 2011_09_30_drive_0027 2011_09_30_drive_0034
        2011_10_03_drive_0027 2011_10_03_drive_0034 2011_10_03_drive_0042 2011_10_03_drive_0047)
jobs=()
for d in "${drives[@]}"; do
  jobs+=("./build/dkf ekf -c config/kitti_0034_100hz.yaml -d data/kitti/extract_100hz/${d}_extract.csv --outages none --no-study -o $out/${d}_100hz $* >$out/${d}_100hz.log 2>&1")
  jobs+=("./build/dkf ekf -c config/kitti_0034_10hz.yaml -d data/kitti/raw_sync/${d}_oxts --outages none --no-study -o $out/${d}_10hz $* >$out/${d}_10hz.log 2>&1")
done
jobs+=("./build/dkf ekf -c config/mems_0708.yaml --outages none --no-study -o $out/mems_0708 $* >$out/mems_0708.log 2>&1")
if command -v parallel >/dev/null; then
  printf '%s\n' "${jobs[@]}" | parallel -j"${DKF_JOBS:-2}" --halt now,fail=1
else
  for j in "${jobs[@]}"; do bash -c "$j"; done
fi
/usr/bin/python3 - "$out" "$tag" <<'PY'
import glob, json, os, sys
out, tag = sys.argv[1], sys.argv[2]
rows = {}
print(f"{'run':32s} {'fixes':>6s} {'rej%':>6s} {'NISp/3':>7s} {'out95p':>7s} {'resumed':>8s} {'NISv/3':>7s} {'out95v':>7s} {'rmse_h':>7s}")
for f in sorted(glob.glob(os.path.join(out, "*", "summary.json"))):
    j = json.load(open(f)); g = j["gnss"]; name = os.path.basename(os.path.dirname(f))
    tried = g["used"] + g["rejected_by_gate"]
    r = {"fixes": tried, "rejected_pct": 100.0 * g["rejected_by_gate"] / max(tried, 1),
         "reacquired": g["reacquired"],
         "nis_pos_ratio": g["nis_position"]["mean_over_expected"],
         "nis_pos_outside_95": g["nis_position"]["share_outside_95_band"],
         "nis_pos_resumed_ratio": g["nis_position_after_resume"]["mean_over_expected"],
         "nis_vel_ratio": g["nis_velocity"]["mean_over_expected"],
         "nis_vel_outside_95": g["nis_velocity"]["share_outside_95_band"],
         "vel_rejected": g["velocity_rejected_by_gate"],
         "rmse_horiz_m": j["rmse_with_gnss_m"]["horizontal"]}
    rows[name] = r
    print(f"{name:32s} {tried:6d} {r['rejected_pct']:6.2f} {r['nis_pos_ratio']:7.2f} {r['nis_pos_outside_95']:7.3f} "
          f"{r['nis_pos_resumed_ratio']:8.2f} {r['nis_vel_ratio']:7.2f} {r['nis_vel_outside_95']:7.3f} {r['rmse_horiz_m']:7.3f}")
json.dump(rows, open(os.path.join(os.path.dirname(out), tag + ".json"), "w"), indent=1)
PY
