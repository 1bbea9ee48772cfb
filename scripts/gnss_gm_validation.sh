#!/usr/bin/env bash
# The Gauss-Markov GNSS error on the validation drives only (docs/gnss-integrity.md, section 5):
# 2011_09_30_drive_0018 and 2011_10_03_drive_0027 at 100 Hz and 10 Hz, with copies of the shipped
# kitti_0034_*.yaml whose white GNSS sigma (data.gnss_sigma_m, vertical twice the horizontal) and any
# imu.* keys are replaced, and any extra dkf ekf options (e.g. --set experimental.gnss_gm_sigma_m=0.03
# --set experimental.gnss_gm_tau_s=100);
# outage study included. Prints per run: rejected genuine fixes, NIS / 3, RMSE with GNSS, study medians.
# Usage: scripts/gnss_gm_validation.sh TAG WHITE_SIGMA_M [imu_key=value...] [-- dkf ekf options...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
tag="${1:?usage: scripts/gnss_gm_validation.sh TAG WHITE_SIGMA_M [imu_key=value...] [-- options...]}"
white="${2:?white sigma (m)}"
shift 2
imu=()
while [[ $# -gt 0 && "$1" != "--" ]]; do imu+=("$1"); shift; done
[[ $# -gt 0 ]] && shift
out="results/gnss_gm_validation/$tag"
mkdir -p "$out"
for r in 100hz 10hz; do
  /usr/bin/python3 - "config/kitti_0034_$r.yaml" "$out/cfg_$r.yaml" "$white" "${imu[@]}" <<'PY'
import re, sys
src, dst, w = sys.argv[1:4]
t = open(src).read()
t = t.replace("gnss_sigma_m: [0.1, 0.1, 0.2]", f"gnss_sigma_m: [{w}, {w}, {2 * float(w)}]")
for kv in sys.argv[4:]:
    k, v = kv.split("=")
    t, n = re.subn(rf"^  {k}: \S+", f"  {k}: {v}", t, flags=re.M)
    if n != 1:
        sys.exit(f"imu key {k} not found in {src}")
open(dst, "w").write(t)
PY
done
for d in 2011_10_03_drive_0027 2011_09_30_drive_0018; do
  ./build/dkf ekf -c "$out/cfg_100hz.yaml" -d "data/kitti/extract_100hz/${d}_extract.csv" --outages none \
    -o "$out/${d}_100hz" "$@" >"$out/${d}_100hz.log" 2>&1
  ./build/dkf ekf -c "$out/cfg_10hz.yaml" -d "data/kitti/raw_sync/${d}_oxts" --outages none \
    -o "$out/${d}_10hz" "$@" >"$out/${d}_10hz.log" 2>&1
done
/usr/bin/python3 - "$out" <<'PY'
import glob, json, os, sys
for f in sorted(glob.glob(os.path.join(sys.argv[1], "*", "summary.json"))):
    j = json.load(open(f)); g = j["gnss"]; tried = g["used"] + g["rejected_by_gate"]
    study = " ".join(f"{s['median_horiz_end_m']:.2f}" for s in j["outage_study"])
    print(f"{os.path.basename(os.path.dirname(f)):28s} rejected {100 * g['rejected_by_gate'] / tried:5.2f} %  "
          f"NIS/3 {g['nis_position']['mean_over_expected']:5.2f}  RMSE {j['rmse_with_gnss_m']['horizontal']:.3f} m  "
          f"study medians (m) {study}")
PY
