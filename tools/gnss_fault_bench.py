#!/usr/bin/env python3
"""GNSS outlier test bench (docs/gnss-integrity.md): injects faults into the GNSS of real drives with
`dkf ekf --gnss-fault` and compares each run with the clean run of the same configuration.

Cases: single-epoch jumps of 5, 10, 20 and 50 m, a 10 s step of 10 m and a 30 s ramp to 15 m, each at
three places of each drive (one run per case, the places 100 s or more apart). For every fault it reports
whether the faulted fixes were rejected (gnss_innovations.csv) and the extra horizontal
error it caused: the largest horizontal distance between the faulted and the clean solution from the
fault's start to 60 s after its end. Genuine fixes rejected: rejected rows of gnss_innovations.csv outside the
fault windows, over the fixes the run tried.

Usage: tools/gnss_fault_bench.py [--dkf build/dkf] [--out results/gnss_faults] [-- extra dkf ekf options]
Writes OUT/bench.json and OUT/bench.md.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

DRIVES = [
    # name, config, places (s on the data's time axis, in stretches with GNSS and no data gaps), data
    # (None: the configuration's)
    ("kitti_0034_100hz", "config/kitti_0034_100hz.yaml", [150.0, 330.0, 480.0], None),
    ("kitti_0034_10hz", "config/kitti_0034_10hz.yaml", [150.0, 330.0, 480.0], None),
    ("mems_0708", "config/mems_0708.yaml", [120.0, 250.0, 400.0], None),
]
# --drives validation: a drive the shipped KITTI settings were chosen on, for choosing a rule (its one
# data gap, at 157 s, lies in the 60 s after the second place in both runs alike).
VALIDATION_DRIVES = [
    ("kitti_0018_100hz", "config/kitti_0034_100hz.yaml", [40.0, 100.0, 200.0],
     "data/kitti/extract_100hz/2011_09_30_drive_0018_extract.csv"),
    ("kitti_0018_10hz", "config/kitti_0034_10hz.yaml", [40.0, 100.0, 200.0],
     "data/kitti/raw_sync/2011_09_30_drive_0018_oxts"),
]
CASES = [
    ("jump_5m", "jump", 0.0, 5.0),
    ("jump_10m", "jump", 0.0, 10.0),
    ("jump_20m", "jump", 0.0, 20.0),
    ("jump_50m", "jump", 0.0, 50.0),
    ("step_10m_10s", "step", 10.0, 10.0),
    ("ramp_15m_30s", "ramp", 30.0, 15.0),
]
AFTER_S = 60.0


def read_solution(path):
    t, lat, lon = [], [], []
    with open(path) as f:
        r = csv.reader(f)
        next(r)
        for row in r:
            t.append(float(row[0]))
            lat.append(math.radians(float(row[1])))
            lon.append(math.radians(float(row[2])))
    return t, lat, lon


def read_rejections(path):
    """(t_s, "position" | "reacquired" | "downweighted", nis) for the position fixes the gate rejected,
    re-acquired or down-weighted."""
    rows = []
    kinds = {"rejected": "position", "reacquired": "reacquired", "downweighted": "downweighted"}
    with open(path) as f:
        for row in csv.DictReader(f):
            if row["kind"] == "position" and row["result"] != "used":
                rows.append((float(row["time_s"]), kinds[row["result"]], float(row["nis"])))
    return rows


def horiz_m(lat1, lon1, lat2, lon2):
    r = 6378137.0
    return r * math.hypot(lat1 - lat2, (lon1 - lon2) * math.cos(lat1))


def run(dkf, cfg, data, out, extra, faults):
    cmd = [dkf, "ekf", "-c", cfg, "--outages", "none", "--no-study", "-o", out] + extra
    if data:
        cmd += ["-d", data]
    for f in faults:
        cmd += ["--gnss-fault", f]
    with open(out + ".log", "w") as log:
        subprocess.run(cmd, check=True, stdout=log, stderr=subprocess.STDOUT)
    return json.load(open(os.path.join(out, "summary.json")))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dkf", default="build/dkf")
    ap.add_argument("--out", default="results/gnss_faults")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--drives", choices=["shipped", "validation"], default="shipped",
                    help="shipped: the configurations' own drives; validation: 2011_09_30_drive_0018")
    ap.add_argument("extra", nargs="*", help="options for dkf ekf (after --)")
    a = ap.parse_args()
    drives = DRIVES if a.drives == "shipped" else VALIDATION_DRIVES
    os.makedirs(a.out, exist_ok=True)
    tasks = []
    for name, cfg, places, data in drives:
        tasks.append((name, cfg, "clean", []))
        for case, kind, dur, size in CASES:
            # North for jumps and steps; the ramp drifts north-east.
            off = (size, 0.0, 0.0) if kind != "ramp" else (size / math.sqrt(2), size / math.sqrt(2), 0.0)
            faults = [f"{kind},{p},{dur},{off[0]:.4f},{off[1]:.4f},{off[2]}" for p in places]
            tasks.append((name, cfg, case, faults))

    data_of = {d[0]: d[3] for d in drives}

    def go(t):
        name, cfg, case, faults = t
        return t, run(a.dkf, cfg, data_of[name], os.path.join(a.out, f"{name}_{case}"), a.extra, faults)

    with ThreadPoolExecutor(a.jobs) as ex:
        done = list(ex.map(go, tasks))
    summaries = {(t[0], t[2]): s for t, s in done}
    report = {"options": a.extra, "drives": {}}
    md = ["| drive | case | place (s) | faulted fixes rejected | faulted fixes down-weighted | extra horizontal error, max (m) | genuine fixes rejected |",
          "|---|---|---|---|---|---|---|"]
    for name, cfg, places, _ in drives:
        ct, clat, clon = read_solution(os.path.join(a.out, f"{name}_clean", "solution.csv"))
        cs = summaries[(name, "clean")]["gnss"]
        drive = {"clean": {"fixes_tried": cs["used"] + cs["rejected_by_gate"], "rejected": cs["rejected_by_gate"],
                           "reacquired": cs["reacquired"], "downweighted": cs.get("downweighted_by_gate", 0)},
                 "cases": {}}
        for case, kind, dur, size in CASES:
            d = os.path.join(a.out, f"{name}_{case}")
            t, lat, lon = read_solution(os.path.join(d, "solution.csv"))
            rej = read_rejections(os.path.join(d, "gnss_innovations.csv"))
            s = summaries[(name, case)]["gnss"]
            assert len(t) == len(ct), f"{d}: epochs differ from the clean run"
            per = []
            windows = [(p, p + max(dur, 0.1)) for p in places]
            for p, end in windows:
                extra = 0.0
                for i in range(len(t)):
                    if p <= t[i] <= end + AFTER_S:
                        extra = max(extra, horiz_m(lat[i], lon[i], clat[i], clon[i]))
                in_win = [r for r in rej if p - 1e-6 <= r[0] < end + 0.05 and r[1] == "position"]
                dw_win = [r for r in rej if p - 1e-6 <= r[0] < end + 0.05 and r[1] == "downweighted"]
                # Faulted fixes in the window: one for a jump; the GNSS rate times the duration else.
                per.append({"start_s": p, "rejected_in_window": len(in_win), "downweighted_in_window": len(dw_win),
                            "extra_horiz_max_m": extra,
                            "reacquired_in_window": sum(1 for r in rej if p <= r[0] < end + AFTER_S and r[1] == "reacquired")})
            outside = [r for r in rej if r[1] == "position" and not any(p - 1e-6 <= r[0] < e + 0.05 for p, e in windows)]
            drive["cases"][case] = {"places": per, "fixes_tried": s["used"] + s["rejected_by_gate"],
                                    "genuine_rejected_outside_windows": len(outside)}
            for q in per:
                md.append(f"| {name} | {case} | {q['start_s']:.0f} | {q['rejected_in_window']}"
                          f"{' (re-acquired ' + str(q['reacquired_in_window']) + ')' if q['reacquired_in_window'] else ''} | "
                          f"{q['downweighted_in_window']} | {q['extra_horiz_max_m']:.3f} | {len(outside)} |")
        report["drives"][name] = drive
    json.dump(report, open(os.path.join(a.out, "bench.json"), "w"), indent=1)
    open(os.path.join(a.out, "bench.md"), "w").write("\n".join(md) + "\n")
    print("\n".join(md))
    for name in report["drives"]:
        c = report["drives"][name]["clean"]
        print(f"{name} clean: {c['rejected']} of {c['fixes_tried']} genuine fixes rejected, {c['reacquired']} re-acquired, "
              f"{c['downweighted']} down-weighted")


if __name__ == "__main__":
    sys.exit(main())
