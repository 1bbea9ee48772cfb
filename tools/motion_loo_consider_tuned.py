#!/usr/bin/python3
"""The consider update with a calibration tuned for it, on the leave-one-out folds of docs/motion.md.

  /usr/bin/python3 tools/motion_loo_consider_tuned.py SWEEP/100hz OUT [--rate 100] [--jobs 2]

SWEEP/100hz: one rate's folder of a scripts/motion_loo.sh sweep (one folder per test drive with its
fold.json, motion.dkfm and the tuning reports tune_learned.json / tune_fixed.json). The previous study
(tools/motion_loo_consider.py) switched the consider update on with calibrations tuned for the ordinary
update. Here each fold's network is tuned again, through the filter, with the consider update in place
(`filter.motion_corrects_position: false` in a copy of the fold's configuration): the same search
(`dkf motion tune`, the same training drives and evaluations), both for the learned sigmas and for the
two fixed sigmas. Per fold and variant the rule, fixed before running, picks the consider-tuned model
where its validation drive's IMU-only t_rel (the tuning's own report) is lower than the ordinary tuned
model's. Then every model runs IMU-only on the fold's test drive, and the outage study with GNSS.
Prints the tables of docs/motion.md and writes OUT/results.json.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import time

import numpy as np

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("root")
ap.add_argument("out")
ap.add_argument("--rate", type=int, default=100, choices=[100, 10])
ap.add_argument("--dkf", default="build/dkf")
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--evaluations", type=int, default=60, help="as scripts/motion_loo.sh (MOTION_TUNE_EVALUATIONS)")
cli = ap.parse_args()
root, out = cli.root, cli.out
if not os.path.isdir(root):
    sys.exit(f"motion_loo_consider_tuned: {root}: no such folder")
os.makedirs(out, exist_ok=True)

base_cfg = f"config/motion/kitti_{cli.rate}hz.yaml"
cfg = os.path.join(out, f"kitti_{cli.rate}hz_consider.yaml")
with open(base_cfg) as f:
    lines = f.read().splitlines()
i = lines.index("filter:")
lines.insert(i + 1, "  motion_corrects_position: false    # the consider update (tools/motion_loo_consider_tuned.py)")
with open(cfg, "w") as f:
    f.write("\n".join(lines) + "\n")


def data_of(drive):
    if cli.rate == 100:
        return f"data/kitti/extract_100hz/{drive}_extract.csv"
    return f"data/kitti/raw_sync/{drive}_oxts"


def run(args, log=None):
    r = subprocess.run([cli.dkf] + args, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(args)}\n{r.stderr}")
    if log:
        with open(log, "w") as f:
            f.write(r.stdout)


def summary(path):
    return json.load(open(os.path.join(path, "summary.json")))


def study(s):
    return {int(x["length_s"]): x["median_horiz_end_m"] for x in s["outage_study"]}


def fold(test):
    src = os.path.join(root, test)
    dst = os.path.join(out, test)
    os.makedirs(dst, exist_ok=True)
    fj = json.load(open(os.path.join(src, "fold.json")))
    t0 = time.time()
    res = {"val": fj["val"]}
    for variant, rep, extra in [("motion_tuned", "tune_learned.json", []),
                                ("fixed_tuned", "tune_fixed.json",
                                 ["--fixed", "--fixed-start", str(fj["nhc_vframe_sigma_mps"])])]:
        old = json.load(open(os.path.join(src, rep)))
        train = [a for d in old["train"] for a in ("--train", d)]
        model = os.path.join(dst, f"{variant}_consider.dkfm")
        report = os.path.join(dst, f"tune_{variant}_consider.json")
        run(["motion", "tune", "-c", cfg, "--model", os.path.join(src, "motion.dkfm")] + train +
            ["--val"] + old["val"] + ["--evaluations", str(cli.evaluations)] + extra +
            ["-o", model, "--report", report], log=os.path.join(dst, f"tune_{variant}_consider.log"))
        new = json.load(open(report))
        v = {"val_ordinary": old["val_mean_t_rel_pct_best"], "val_consider": new["val_mean_t_rel_pct_best"],
             "train_ordinary": old["train_mean_t_rel_pct_best"], "train_consider": new["train_mean_t_rel_pct_best"]}
        # Test drive: IMU only, and the outage study with GNSS; ordinary runs come from the sweep.
        od = summary(os.path.join(src, f"imu_{variant}"))["odometry"]
        v["test_ordinary"] = od["t_rel_pct"]
        v["test_ordinary_r_rel"] = od["r_rel_deg_per_100m"]
        v["study_ordinary"] = study(summary(os.path.join(src, f"study_{variant}")))
        imu = os.path.join(dst, f"imu_{variant}_consider")
        run(["ekf", "-c", base_cfg, "-d", data_of(test), "--imu-only", "--motion-model", model,
             "--motion-use", "nhc", "--motion-keeps-position", "-o", imu])
        od = summary(imu)["odometry"]
        v["test_consider"] = od["t_rel_pct"]
        v["test_consider_r_rel"] = od["r_rel_deg_per_100m"]
        st = os.path.join(dst, f"study_{variant}_consider")
        run(["ekf", "-c", base_cfg, "-d", data_of(test), "--motion-model", model, "--motion-use", "nhc",
             "--motion-keeps-position", "-o", st])
        v["study_consider"] = study(summary(st))
        v["chosen"] = "consider" if v["val_consider"] < v["val_ordinary"] else "ordinary"
        res[variant] = v
    res["wall_s"] = time.time() - t0
    print(f"{test}: done in {res['wall_s']:.0f} s", flush=True)
    return test, res


tests = sorted(d for d in os.listdir(root) if os.path.isfile(os.path.join(root, d, "fold.json")))
with concurrent.futures.ThreadPoolExecutor(cli.jobs) as ex:
    results = dict(ex.map(fold, tests))
json.dump(results, open(os.path.join(out, "results.json"), "w"), indent=1)

for variant in ["motion_tuned", "fixed_tuned"]:
    print(f"\n{variant}: IMU-only t_rel % (r_rel deg/100 m)")
    print("| test drive | val: ordinary / consider-tuned | test ordinary | test consider-tuned | chosen | test chosen |")
    print("|---|---|---:|---:|---|---:|")
    acc = []
    for t in tests:
        v = results[t][variant]
        ch = v["test_consider"] if v["chosen"] == "consider" else v["test_ordinary"]
        acc.append([v["test_ordinary"], v["test_consider"], ch])
        print(f"| {t} | {v['val_ordinary']:.2f} / {v['val_consider']:.2f} | {v['test_ordinary']:.2f} ({v['test_ordinary_r_rel']:.2f}) "
              f"| {v['test_consider']:.2f} ({v['test_consider_r_rel']:.2f}) | {v['chosen']} | {ch:.2f} |")
    m = np.mean(acc, axis=0)
    print(f"| **mean** | | {m[0]:.2f} | {m[1]:.2f} | | {m[2]:.2f} |")

print("\nOutage study with GNSS, consider-tuned / ordinary tuned, median over the drives of the per-drive ratios")
for variant in ["motion_tuned", "fixed_tuned"]:
    for L in (30, 60):
        r = [results[t][variant]["study_consider"][L] / results[t][variant]["study_ordinary"][L] for t in tests
             if results[t][variant]["study_ordinary"].get(L) and results[t][variant]["study_consider"].get(L)]
        if r:
            print(f"{variant} {L} s: {np.median(r):.2f} over {len(r)} drives")
