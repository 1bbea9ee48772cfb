#!/usr/bin/env bash
# Issue 23's multi-drive experiment on the repository's own data: the deep configuration's first
# variant trained with `dkf train` on seven KITTI 10 Hz drives (several -d), then run with `dkf run`
# on the two held-out drives, beside `dkf ekf` on them; the outage study's 30 s medians pooled over
# both drives. The held-out drives (2011_09_30_drive_0018, 2011_10_03_drive_0042: the longest
# drive of each date after the training config's own 0034 and 0027, both long enough for 30 s study
# outages) were chosen before any result was seen.
# Usage: [CFG=config.yaml] scripts/multi_drive_training.sh [DKF [OUT [dkf train options]]]
#   DKF: the program (default build/dkf; an old commit's build for a bisect), OUT: results folder.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dkf="${1:-$root/build/dkf}"
out="${2:-$root/results/multi_drive}"
shift 2 || shift $# || true
cd "$root"
cfg="${CFG:-config/experiments/dkf_0034_10hz.yaml}"  # CFG: another deep configuration (e.g. a seed)
raw=data/kitti/raw_sync
train=(2011_09_30_drive_0016 2011_09_30_drive_0020 2011_09_30_drive_0027 2011_09_30_drive_0034
  2011_10_03_drive_0027 2011_10_03_drive_0034 2011_10_03_drive_0047)
held=(2011_09_30_drive_0018 2011_10_03_drive_0042)
mkdir -p "$out"
data=()
for d in "${train[@]}"; do data+=(-d "$raw/${d}_oxts"); done
start=$(date +%s.%N)
"$dkf" train -c "$cfg" -m "$out/model.dkfm" "${data[@]}" "$@" >"$out/train.log"
awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "train: %.1f s wall\n", b - a }'
for h in "${held[@]}"; do
  "$dkf" run -c "$cfg" -m "$out/model.dkfm" -d "$raw/${h}_oxts" -o "$out/deep_$h" >/dev/null
  [[ -f "$out/ekf_$h/outage_study.csv" ]] || "$dkf" ekf -c "$cfg" -d "$raw/${h}_oxts" -o "$out/ekf_$h" >/dev/null
done
/usr/bin/python3 - "$out" "${held[@]}" <<'PY'
import csv, statistics, sys
out, held = sys.argv[1], sys.argv[2:]
for filt in ("deep", "ekf"):
    row = []
    for L in (10, 20, 30, 60):
        e = [float(r["horiz_end_m"]) for h in held
             for r in csv.DictReader(open(f"{out}/{filt}_{h}/outage_study.csv"))
             if abs(float(r["length_s"]) - L) < 1e-9]
        row.append(f"{L} s: {statistics.median(e):.2f} m (n={len(e)})")
    print(f"{filt}: pooled median horizontal end error, " + ", ".join(row))
PY
sha256sum "$out/model.dkfm" | cut -c1-16
