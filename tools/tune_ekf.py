#!/usr/bin/python3
"""Choose the EKF's noise settings on VALIDATION drives (never on the test drive).

Runs `dkf ekf` over a grid of settings on each validation data set, reads summary.json, and ranks the settings
by the outage-study errors (mean over outage lengths of log(median) + 0.5 log(95th percentile) of the
horizontal error at the outage end). Prints the table and writes it as CSV.

Example (what chose the settings of config/kitti_0034_*.yaml):
  /usr/bin/python3 tools/tune_ekf.py --rate 10 --grid coarse --out docs/tuning/ekf_10hz_coarse.csv
  /usr/bin/python3 tools/tune_ekf.py --rate 10 --grid refine --out docs/tuning/ekf_10hz_refine.csv
  (and the same with --rate 100)
"""
import argparse
import concurrent.futures as cf
import itertools
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VALIDATION = ["2011_10_03_drive_0027", "2011_09_30_drive_0018"]  # 2011_10_03_drive_0034 is the test drive

GRIDS = {
    # First pass: every noise term and the gyro re-timing.
    "coarse": {
        "vrw_mps_sqrt_h": [0.05, 0.3, 1.0],
        "arw_deg_sqrt_h": [0.2, 1.0],
        "gyro_bias_deg_h": [2.0, 20.0],
        "acc_bias_mgal": [50.0, 300.0],
        "gnss_sigma_m": [0.1, 0.3],
        "gyro_lag_s": [0.0, 0.055],
        "gnss_velocity": ["false"],
    },
    # Second pass around the coarse optimum (bias terms, GNSS sigma and lag fixed at their best there),
    # with GNSS velocity updates on and off.
    "refine": {
        "vrw_mps_sqrt_h": [0.3, 1.0, 3.0],
        "arw_deg_sqrt_h": [0.2, 1.0, 3.0],
        "gyro_bias_deg_h": [2.0],
        "acc_bias_mgal": [50.0],
        "gnss_sigma_m": [0.05, 0.1],
        "gyro_lag_s": [0.0],
        "gnss_velocity": ["false", "true"],
    },
}


def data_args(drive, rate):
    if rate == 10:
        return ["--format", "kitti_oxts", "-d", os.path.join(ROOT, "data/kitti/raw_sync", drive + "_oxts")]
    return ["--format", "kitti_csv", "-d", os.path.join(ROOT, "data/kitti/extract_100hz", drive + "_extract.csv")]


def run_one(dkf, setting, drive, rate, workdir):
    cfg = os.path.join(workdir, "cfg.yaml")
    with open(cfg, "w") as f:
        f.write("imu:\n")
        for k in ("vrw_mps_sqrt_h", "arw_deg_sqrt_h", "gyro_bias_deg_h", "acc_bias_mgal", "gyro_lag_s"):
            f.write(f"  {k}: {setting[k]}\n")
        s = setting["gnss_sigma_m"]
        f.write(f"data:\n  gnss_sigma_m: [{s}, {s}, {2 * s}]\n")
        f.write(f"filter:\n  gnss_velocity: {setting['gnss_velocity']}\n")
    out = os.path.join(workdir, "out")
    subprocess.run([dkf, "ekf", "-c", cfg, "-o", out] + data_args(drive, rate), check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def score(summaries):
    terms = []
    for s in summaries:
        for row in s["outage_study"]:
            terms.append(math.log(row["median_horiz_end_m"]) + 0.5 * math.log(row["p95_horiz_end_m"]))
    return sum(terms) / len(terms)


def evaluate(args_tuple):
    dkf, setting, rate = args_tuple
    with tempfile.TemporaryDirectory() as tmp:
        sums = []
        for i, drive in enumerate(VALIDATION):
            wd = os.path.join(tmp, str(i))
            os.makedirs(wd)
            sums.append(run_one(dkf, setting, drive, rate, wd))
    medians = {f"{d}_{int(r['length_s'])}s": r["median_horiz_end_m"] for d, s in zip(VALIDATION, sums)
               for r in s["outage_study"]}
    return setting, score(sums), medians, [s["rmse_with_gnss_m"]["horizontal"] for s in sums]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rate", type=int, choices=[10, 100], required=True)
    ap.add_argument("--dkf", default=os.path.join(ROOT, "build", "dkf"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None)
    ap.add_argument("--grid", choices=list(GRIDS), default="coarse")
    a = ap.parse_args()
    grid = GRIDS[a.grid]
    keys = list(grid)
    settings = [dict(zip(keys, v)) for v in itertools.product(*(grid[k] for k in keys))]
    results = []
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        for n, r in enumerate(ex.map(evaluate, [(a.dkf, s, a.rate) for s in settings]), 1):
            results.append(r)
            print(f"\r{n}/{len(settings)}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    results.sort(key=lambda r: r[1])
    header = keys + ["score", "rmse_gnss_" + VALIDATION[0], "rmse_gnss_" + VALIDATION[1]] + list(results[0][2])
    lines = [",".join(header)]
    for setting, sc, med, rm in results:
        lines.append(",".join([str(setting[k]) for k in keys] + [f"{sc:.4f}", f"{rm[0]:.3f}", f"{rm[1]:.3f}"] +
                              [f"{med[k]:.2f}" for k in results[0][2]]))
    print("\n".join(lines[:12]))
    if a.out:
        os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
        with open(a.out, "w") as f:
            f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
