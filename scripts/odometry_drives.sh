#!/usr/bin/env bash
# The KITTI odometry metric (docs/odometry.md) of IMU dead reckoning on the eight KITTI drives of
# AI-IMU's table: the EKF with the non-holonomic constraint at 100 Hz (config/kitti_0034_100hz_nhc.yaml,
# whose settings were chosen on 2011_10_03_drive_0027 and 2011_09_30_drive_0018), GNSS used for the
# first 10 s only (one outage to the end of the drive), then `dkf eval odometry` against each drive's
# reference. Writes results/odometry/<drive>/ (run and odometry.json), results/odometry/results.json
# and results/odometry/odometry.png (tools/plot_odometry.py). Needs build/dkf (scripts/setup.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
out=results/odometry
cfg=config/kitti_0034_100hz_nhc.yaml
mkdir -p "$out"
for d in 2011_10_03_drive_0027 2011_10_03_drive_0042 2011_10_03_drive_0034 2011_09_30_drive_0016 \
         2011_09_30_drive_0018 2011_09_30_drive_0020 2011_09_30_drive_0027 2011_09_30_drive_0034; do
  f="data/kitti/extract_100hz/${d}_extract.csv"
  ./build/dkf ekf -c "$cfg" -d "$f" --outages 10:100000 --no-study -o "$out/$d" >"$out/$d.ekf.log"
  ./build/dkf eval odometry -s "$out/$d/solution.csv" -c "$cfg" -d "$f" --json "$out/$d/odometry.json" >"$out/$d.odometry.log"
  echo "$d $(grep '^| all' "$out/$d.odometry.log")"
done
/usr/bin/python3 - "$out" <<'PY'
import glob, json, os, sys
out = sys.argv[1]
r = {}
for f in sorted(glob.glob(os.path.join(out, "*", "odometry.json"))):
    j = json.load(open(f))
    r[os.path.basename(os.path.dirname(f))] = {
        "t_rel_pct": j["t_rel_pct"], "r_rel_deg_per_100m": j["r_rel_deg_per_100m"], "segments": j["segments"],
        "label": "dkf EKF + NHC, GNSS off after 10 s, 100 Hz"}
json.dump(r, open(os.path.join(out, "results.json"), "w"), indent=1)
PY
/usr/bin/python3 tools/plot_odometry.py "$out/results.json" --out "$out/odometry.png"
