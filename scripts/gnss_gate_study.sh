#!/usr/bin/env bash
# The gate must not cost accuracy (docs/gnss-integrity.md): runs each shipped configuration with its
# defaults (gate on) and with the gate, re-acquisition and noise adaptation off, outage study included,
# and prints the study medians side by side with their ratio. Writes results/gnss_gate_study/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
out=results/gnss_gate_study
mkdir -p "$out"
off=(--set filter.innovation_gate_chi2=0 --set filter.gnss_reacquire_drift_mps=0
     --set filter.gnss_reacquire_after_s=0 --set filter.gnss_adapt_tau_s=0)
# GATE_STUDY_ARGS: more dkf ekf options for the runs with the defaults (a candidate rule), e.g.
# "--set filter.gnss_downweight_below_chi2=400"; GATE_STUDY_OUT: another results folder.
read -r -a cand <<<"${GATE_STUDY_ARGS:-}"
out=${GATE_STUDY_OUT:-$out}
mkdir -p "$out"
jobs=()
for c in kitti_0034_100hz kitti_0034_10hz kitti_0034_100hz_nhc kitti_0034_10hz_nhc mems_0708 mems_0708_nhc; do
  jobs+=("./build/dkf ekf -c config/$c.yaml -o $out/${c}_default ${cand[*]} >$out/${c}_default.log 2>&1")
  jobs+=("./build/dkf ekf -c config/$c.yaml -o $out/${c}_gateoff ${off[*]} >$out/${c}_gateoff.log 2>&1")
done
if command -v parallel >/dev/null; then
  printf '%s\n' "${jobs[@]}" | parallel -j"${DKF_JOBS:-2}" --halt now,fail=1
else
  for j in "${jobs[@]}"; do bash -c "$j"; done
fi
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
res = {}
print(f"{'configuration':24s} {'length':>6s} {'gate off':>9s} {'default':>9s} {'ratio':>6s}   rejected (default)")
for c in ["kitti_0034_100hz", "kitti_0034_10hz", "kitti_0034_100hz_nhc", "kitti_0034_10hz_nhc", "mems_0708", "mems_0708_nhc"]:
    d = json.load(open(f"{out}/{c}_default/summary.json")); o = json.load(open(f"{out}/{c}_gateoff/summary.json"))
    g = d["gnss"]
    for a, b in zip(o["outage_study"], d["outage_study"]):
        r = b["median_horiz_end_m"] / a["median_horiz_end_m"]
        res.setdefault(c, []).append({"length_s": a["length_s"], "gate_off_median_m": a["median_horiz_end_m"],
                                      "default_median_m": b["median_horiz_end_m"], "ratio": r})
        print(f"{c:24s} {a['length_s']:6.0f} {a['median_horiz_end_m']:9.3f} {b['median_horiz_end_m']:9.3f} {r:6.3f}   "
              f"{g['rejected_by_gate']} of {g['used'] + g['rejected_by_gate']}, {g['reacquired']} re-acquired")
json.dump(res, open(f"{out}/study.json", "w"), indent=1)
PY
