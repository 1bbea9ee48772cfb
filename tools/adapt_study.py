#!/usr/bin/python3
"""Online adaptation of the motion measurements against the fixed constraint (docs/results/online_adaptation.md).

On the KITTI 100 Hz drives of the leave-one-out study (config/motion/kitti_100hz.yaml, each drive's fixed
constraint sigma as its fold chose it on its validation drive, docs/results/motion_loo.json), per drive:

- fixed: `dkf ekf --nhc SIGMA` (the oracle bounds' fixed run);
- adapted: the same with `--set motion_adapt.enabled=true` and any --set given after "--".

And the MEMS drive (config/mems_0708_nhc.yaml, its study on the test part) the same two ways.

  tools/adapt_study.py [--drives D1,D2] [--no-mems] [--out FILE.json] [-- --set motion_adapt.KEY=VALUE ...]
Prints per drive and length the median and p95 horizontal error at the outage ends, and the geometric
means of adapted / fixed over the drives.
"""
import argparse
import json
import math
import os
import subprocess
import tempfile

from study_common import ROOT, split_dkf_args


def dkf(*args):
    r = subprocess.run(["nice", os.path.join(ROOT, "build", "dkf"), *args], cwd=ROOT, capture_output=True,
                       text=True)
    if r.returncode:
        raise SystemExit(f"adapt_study.py: dkf {' '.join(args)} failed:\n{r.stderr}")


def study(folder):
    j = json.load(open(os.path.join(folder, "summary.json")))
    return {str(int(x["length_s"])): {"median": x["median_horiz_end_m"], "p95": x.get("p95_horiz_end_m")}
            for x in j["outage_study"]}


def geo_mean(xs):
    xs = [x for x in xs if x is not None and x > 0 and math.isfinite(x)]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else None


def main():
    own, extra = split_dkf_args()
    ap = argparse.ArgumentParser()
    ap.add_argument("--drives", default="")
    ap.add_argument("--no-mems", action="store_true")
    ap.add_argument("--out", default="")
    a = ap.parse_args(own)
    sweep = json.load(open(os.path.join(ROOT, "docs", "results", "motion_loo.json")))
    folds = sweep["folds"]["100hz"]
    if a.drives:
        keep = a.drives.split(",")
        folds = [f for f in folds if f["drive"] in keep]
    adapt = ["--set", "motion_adapt.enabled=true", *extra]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for fold in folds:
            drive, nhc = fold["drive"], fold["nhc_sigma_mps"]
            data = f"data/kitti/extract_100hz/{drive}_extract.csv"
            base = ["ekf", "-c", "config/motion/kitti_100hz.yaml", "-d", data, "--nhc", f"{nhc:g}"]
            dkf(*base, "-o", os.path.join(tmp, "f"))
            dkf(*base, *adapt, "-o", os.path.join(tmp, "a"))
            rows.append({"drive": drive, "nhc_sigma_mps": nhc, "fixed": study(os.path.join(tmp, "f")),
                         "adapted": study(os.path.join(tmp, "a"))})
            print_row(rows[-1])
        if not a.no_mems:
            cfg = ["ekf", "-c", "config/mems_0708_nhc.yaml"]
            dkf(*cfg, "-o", os.path.join(tmp, "f"))
            dkf(*cfg, *adapt, "-o", os.path.join(tmp, "a"))
            mems = {"drive": "mems_0708 (test part)", "fixed": study(os.path.join(tmp, "f")),
                    "adapted": study(os.path.join(tmp, "a"))}
            print_row(mems)
    kitti = [r for r in rows]
    for L in ["10", "20", "30", "60"]:
        g = geo_mean([r["adapted"][L]["median"] / r["fixed"][L]["median"] for r in kitti
                      if L in r["fixed"] and L in r["adapted"] and r["fixed"][L]["median"] > 0])
        print(f"KITTI geometric mean adapted/fixed median, {L} s: {g if g is None else round(g, 3)}")
    if a.out:
        json.dump({"extra": extra, "kitti": rows, "mems": None if a.no_mems else mems}, open(a.out, "w"), indent=1)


def print_row(r):
    for L in sorted(r["fixed"], key=int):
        f, d = r["fixed"][L], r["adapted"].get(L, {})
        print(f"{r['drive']} {L:>2} s: median fixed {f['median']:.2f} adapted {d.get('median', float('nan')):.2f}"
              f" | p95 fixed {f['p95'] or float('nan'):.2f} adapted {d.get('p95') or float('nan'):.2f}", flush=True)


if __name__ == "__main__":
    main()
