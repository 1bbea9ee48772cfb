#!/usr/bin/env bash
# Receiver inputs at drive level (docs/formats.md, "Receiver logs"): the rtklibexplorer drive's
# RTKLIB solution written as a u-blox receiver would log it, UBX NAV-PVT and NMEA 0183, with seeded
# faults (dkf convert), then config/mems_0708.yaml run on the .pos and on each log (its copies
# results/receivers_0708/mems_0708_{ubx,nmea}.yaml with only data.gnss changed, made here so that
# they follow the shipped configuration). Prints RMSE with GNSS, outage-end errors and the readers'
# counts against the injected faults. Needs build/dkf (scripts/setup.sh).
# Usage: scripts/receiver_drive.sh [faults [seed]]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
faults="${1:-bad_checksum=20,truncated=20,garbage=30,foreign=50}"
seed="${2:-1}"
out=results/receivers_0708
mkdir -p "$out"
pos=data/rtklibexplorer/drive_0708/gnss_1934_sf.pos
for f in ubx nmea; do
  ./build/dkf convert --pos "$pos" --format "$f" --out "$out/gnss_1934_faults.$f" --faults "$faults" \
    --seed "$seed" | tee "$out/convert_$f.log"
done
./build/dkf ekf -c config/mems_0708.yaml -o "$out/pos" >"$out/pos.log"
for f in ubx nmea; do
  # The same configuration with data.gnss from the log; its paths are relative to its folder.
  /usr/bin/python3 - "$f" "$out" <<'PY'
import re, sys
fmt, out = sys.argv[1], sys.argv[2]
s = open("config/mems_0708.yaml").read()
gnss = re.search(r"  gnss:\n    path: [^\n]*\n    format: rtklib_pos\n", s)
assert gnss, "config/mems_0708.yaml: data.gnss is not the .pos block this script replaces"
s = s[:gnss.start()] + f"  gnss:\n    path: gnss_1934_faults.{fmt}\n    format: {fmt}\n" + s[gnss.end():]
s = s.replace("../data/", "../../data/")
open(f"{out}/mems_0708_{fmt}.yaml", "w").write(
    f"# Made by scripts/receiver_drive.sh from config/mems_0708.yaml: data.gnss from the {fmt} log.\n" + s)
PY
  ./build/dkf ekf -c "$out/mems_0708_$f.yaml" -o "$out/$f" >"$out/$f.log"
  grep "GNSS receiver log" "$out/$f.log"
done
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
runs = {k: json.load(open(os.path.join(out, k, "summary.json"))) for k in ("pos", "ubx", "nmea")}
def row(k, j):
    o = {s["length_s"]: s for s in j["outage_study"]}
    cells = [f"{j['rmse_with_gnss_m']['horizontal']:.3f}", f"{j['rmse_with_gnss_m']['3d']:.3f}"]
    cells += [f"{o[l]['median_horiz_end_m']:.2f} / {o[l]['max_horiz_end_m']:.2f}" for l in sorted(o)]
    return f"| {k} | " + " | ".join(cells) + " |"
lengths = sorted(s["length_s"] for s in runs["pos"]["outage_study"])
print("| GNSS input | RMSE with GNSS, horizontal (m) | 3D (m) | " +
      " | ".join(f"{l:g} s outage end, median / max (m)" for l in lengths) + " |")
print("|---" * (3 + len(lengths)) + "|")
for k, j in runs.items():
    print(row(k, j))
base = runs["pos"]
for k in ("ubx", "nmea"):
    j = runs[k]
    rel = [j["rmse_with_gnss_m"]["horizontal"] / base["rmse_with_gnss_m"]["horizontal"] - 1]
    bo = {s["length_s"]: s for s in base["outage_study"]}
    rel += [s["median_horiz_end_m"] / bo[s["length_s"]]["median_horiz_end_m"] - 1 for s in j["outage_study"]]
    print(f"{k} against pos: " + ", ".join(f"{100 * r:+.1f} %" for r in rel) +
          " (horizontal RMSE, then each outage length's median end error)")
PY
