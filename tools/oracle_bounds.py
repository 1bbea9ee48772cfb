#!/usr/bin/python3
"""How far could any motion measurement bring a GNSS outage? (issue 25, docs/motion.md "Oracle bounds".)

On the leave-one-out study's drives and outage plans (config/motion/kitti_<rate>hz.yaml, each drive's fixed
constraint sigma as chosen on its validation drive in docs/results/motion_loo.json), runs per drive:

- the fixed constraint: `dkf ekf --nhc SIGMA` (the same run as the sweep's study_fixed_nhc, re-run here and
  checked against it);
- the oracles, `dkf eval oracle --oracle K` with the same constraint outside the outages: lateral (the
  reference's lateral and vertical body velocity: a perfect constraint), velocity (the whole body velocity: a
  perfect constraint and speed), velocity_heading (and the reference's heading at each outage's start),
  ned_velocity (the true NED velocity: the floor of every motion aid);

and puts them beside the learned constraint of the same folds (docs/results/motion_loo.json: study_learned,
study_motion_tuned; measured by scripts/motion_loo.sh, not re-run here). Also the MEMS drive
(config/mems_0708_nhc.yaml's study on the test part; its RTK reference has no attitude: ned_velocity only).

  tools/oracle_bounds.py [--rates 100,10] [--sigma 0.05] [--out docs/results/oracle_bounds]
Writes OUT.json and OUT.md. About 2 minutes on 2 cores.
"""
import argparse
import json
import math
import os
import subprocess
import tempfile

from study_common import ROOT

ORACLES = ["lateral", "velocity", "velocity_heading", "ned_velocity"]
LENGTHS = ["10", "20", "30", "60"]


def dkf(*args):
    r = subprocess.run([os.path.join(ROOT, "build", "dkf"), *args], cwd=ROOT, capture_output=True, text=True)
    if r.returncode:
        raise SystemExit(f"oracle_bounds.py: dkf {' '.join(args)} failed:\n{r.stderr}")


def medians(folder):
    j = json.load(open(os.path.join(folder, "summary.json")))
    return {str(int(x["length_s"])): x["median_horiz_end_m"] for x in j["outage_study"]}


def study_of(entry):
    """A sweep's study_* entry: {length: {median, p95}} -> {length: median}."""
    return {k: v["median"] for k, v in entry.items()}


def geo_mean(xs):
    xs = [x for x in xs if x is not None and x > 0 and math.isfinite(x)]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else None


def kitti(rate, sigma, tmp, sweep):
    cfg = os.path.join("config", "motion", f"kitti_{rate}hz.yaml")
    rows = []
    for fold in sweep["folds"][f"{rate}hz"]:
        drive = fold["drive"]
        data = (f"data/kitti/extract_100hz/{drive}_extract.csv" if rate == 100
                else f"data/kitti/raw_sync/{drive}_oxts")
        nhc = fold["nhc_sigma_mps"]
        out = os.path.join(tmp, f"{rate}_{drive}_fixed")
        dkf("ekf", "-c", cfg, "-d", data, "--nhc", f"{nhc:g}", "-o", out)
        row = {"drive": drive, "nhc_sigma_mps": nhc, "fixed": medians(out),
               "fixed_sweep": study_of(fold["study_fixed_nhc"]),
               "learned": study_of(fold["study_learned"]), "learned_tuned": study_of(fold["study_motion_tuned"])}
        for k in ORACLES:
            out = os.path.join(tmp, f"{rate}_{drive}_{k}")
            dkf("eval", "oracle", "-c", cfg, "-d", data, "--oracle", k, "--sigma", f"{sigma:g}",
                "--set", f"filter.nhc_sigma_mps={nhc:g}", "-o", out)
            row[k] = medians(out)
        rows.append(row)
    return rows


def mems(sigma, tmp):
    cfg = "config/mems_0708_nhc.yaml"
    out = os.path.join(tmp, "mems_fixed")
    dkf("ekf", "-c", cfg, "-o", out)
    row = {"drive": "rtklibexplorer drive_0708 (test part)", "fixed": medians(out)}
    out = os.path.join(tmp, "mems_ned")
    dkf("eval", "oracle", "-c", cfg, "--oracle", "ned_velocity", "--sigma", f"{sigma:g}", "-o", out)
    row["ned_velocity"] = medians(out)
    return row


def ratio_table(rows, columns, base="fixed"):
    """Geometric mean over drives of column / base, per outage length."""
    out = {}
    for c in columns:
        out[c] = {L: geo_mean([r[c].get(L, math.nan) / r[base][L] for r in rows
                               if L in r[base] and L in r[c] and r[base][L] > 0]) for L in LENGTHS}
    return out


def fmt(x, d=2):
    return "–" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{d}f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rates", default="100,10")
    ap.add_argument("--sigma", type=float, default=0.05, help="the oracles' sigma, m/s (fixed before running)")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "results", "oracle_bounds"))
    a = ap.parse_args()
    sweep = json.load(open(os.path.join(ROOT, "docs", "results", "motion_loo.json")))
    res = {"sigma_mps": a.sigma, "rates": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for rate in [int(r) for r in a.rates.split(",")]:
            res["rates"][str(rate)] = kitti(rate, a.sigma, tmp, sweep)
        res["mems"] = mems(a.sigma, tmp)
    json.dump(res, open(a.out + ".json", "w"), indent=1)

    cols = ["learned", "learned_tuned"] + ORACLES
    md = [f"# Oracle bounds for the motion measurements (`tools/oracle_bounds.py`, oracle sigma {a.sigma:g} m/s)", ""]
    for rate, rows in res["rates"].items():
        md += [f"## KITTI, {rate} Hz, the nine leave-one-out test drives", "",
               "Median horizontal error at the outage end (m), per drive and length; fixed: the constraint with the "
               "fold's validation-chosen sigma (re-run here; sweep: the same run in docs/results/motion_loo.json); "
               "learned: the sweep's learned constraint as trained and with its calibration tuned.", ""]
        md += ["| drive | L | fixed (sweep) | learned | learned tuned | lateral | velocity | velocity + heading | NED velocity |",
               "|---|---|---|---|---|---|---|---|---|"]
        for r in rows:
            for L in LENGTHS:
                if L not in r["fixed"]:
                    continue
                md.append(f"| {r['drive']} | {L} s | {fmt(r['fixed'][L])} ({fmt(r['fixed_sweep'].get(L))}) | "
                          + " | ".join(fmt(r[c].get(L)) for c in cols) + " |")
        rt = ratio_table(rows, cols)
        md += ["", "Geometric mean over the drives of each column / fixed:", "",
               "| length | learned | learned tuned | lateral | velocity | velocity + heading | NED velocity | gap to velocity closed by learned tuned |",
               "|---|---|---|---|---|---|---|---|"]
        for L in LENGTHS:
            lt, ov = rt["learned_tuned"][L], rt["velocity"][L]
            closed = (1 - lt) / (1 - ov) if lt is not None and ov is not None and ov < 1 else None
            md.append(f"| {L} s | " + " | ".join(fmt(rt[c][L]) for c in cols) + f" | {fmt(closed)} |")
        md.append("")
    m = res["mems"]
    md += ["## MEMS drive (config/mems_0708_nhc.yaml, outages on the test part)", "",
           "| length | fixed | NED velocity |", "|---|---|---|"]
    for L in LENGTHS:
        if L in m["fixed"]:
            md.append(f"| {L} s | {fmt(m['fixed'][L])} | {fmt(m['ned_velocity'].get(L))} |")
    open(a.out + ".md", "w").write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
