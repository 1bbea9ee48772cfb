#!/usr/bin/python3
"""Each leave-one-out fold of docs/motion.md tuned again through the filter, another way.

  /usr/bin/python3 tools/motion_loo_retune.py --mode consider SWEEP/100hz OUT [--rate 100] [--jobs 2]
  /usr/bin/python3 tools/motion_loo_retune.py --mode outages SWEEP/100hz OUT [--rate 100] [--jobs 2]
  /usr/bin/python3 tools/motion_loo_retune.py --mode augment SWEEP/100hz OUT [--rate 100] [--jobs 2]
  /usr/bin/python3 tools/motion_loo_retune.py --mode network SWEEP/100hz OUT [--rate 100] [--jobs 2]

SWEEP/100hz: one rate's folder of a scripts/motion_loo.sh sweep (one folder per test drive with its
fold.json, motion.dkfm, the tuning reports tune_learned.json / tune_fixed.json and the runs
imu_*/study_*). Each fold's network, as trained, is tuned again with `dkf motion tune` on the same
training drives and with the same number of evaluations, for the learned sigmas and for the fixed
constraint's two sigmas:

--mode consider: with the consider update in place (`experimental.motion_corrects_position: false` in a copy of
  the configuration). The rule, fixed before running: per fold and variant the consider-tuned model
  replaces the ordinary tuned one where its validation drive's IMU-only t_rel (each tuning's own
  report) is lower.
--mode outages: on the training drives' outage study with GNSS (`experimental.tune_objective: outages`: the geometric
  mean of the 30 s and 60 s medians) instead of their IMU-only t_rel. No choice is made: the outage
  study uses the outage-tuned models, as fixed before running.

--mode augment: the fold's network (its layers as the sweep chose them) trained again with AI-IMU's bias
  augmentation at two levels fixed before running (100 deg/h and 5000 mGal, the MEMS configuration's
  bias sigmas, and four times them); among the sweep's network and these two, the one with the lowest
  validation loss (the training's own criterion) is tuned on t_rel as the sweep tunes. Only the learned
  variant; the fixed constraint is not retrained.

--mode network: the fold's tuned model (motion_tuned.dkfm, its calibration kept) with the head's lateral
  and vertical sigma rows trained through the filter (`dkf motion tune`, `experimental.tune_mode: network`, BOBYQA, on the same
  training drives' IMU-only t_rel; --evaluations defaults to 400 here). The rule, fixed before running:
  the network-tuned model replaces the tuned one where its validation drive's IMU-only t_rel is lower.
  Only the learned variant.

Then every model runs IMU-only on the fold's test drive, and the outage study with GNSS. Prints the
tables of docs/motion.md and writes OUT/results.json.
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
ap.add_argument("--mode", required=True, choices=["consider", "outages", "augment", "network"])
ap.add_argument("--rate", type=int, default=100, choices=[100, 10])
ap.add_argument("--dkf", default="build/dkf")
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--evaluations", type=int, default=None,
                help="as scripts/motion_loo.sh (MOTION_TUNE_EVALUATIONS, 60); --mode network 400")
cli = ap.parse_args()
root, out = cli.root, cli.out
if not os.path.isdir(root):
    sys.exit(f"motion_loo_retune: {root}: no such folder")
os.makedirs(out, exist_ok=True)
consider = cli.mode == "consider"
augment = cli.mode == "augment"
network = cli.mode == "network"
learned_only = augment or network
if cli.evaluations is None:
    cli.evaluations = 400 if network else 60
tag = {"consider": "consider", "outages": "outage", "augment": "augment", "network": "network"}[cli.mode]
AUGMENT_LEVELS = [(0.000484814, 0.05), (0.001939255, 0.2)]  # gyro rad/s (100, 400 deg/h), accelerometer m/s^2

base_cfg = f"config/motion/kitti_{cli.rate}hz.yaml"
tune_cfg, run_flags, tune_flags = base_cfg, [], ["--set", "experimental.tune_objective=outages"]
if consider:
    tune_cfg = os.path.join(out, f"kitti_{cli.rate}hz_consider.yaml")
    with open(base_cfg) as f:
        lines = f.read().splitlines()
    lines += ["experimental:", "  motion_corrects_position: false    # the consider update (tools/motion_loo_retune.py)"]
    with open(tune_cfg, "w") as f:
        f.write("\n".join(lines) + "\n")
    run_flags, tune_flags = ["--set", "experimental.motion_corrects_position=false"], []
if augment:
    tune_flags = []
if network:
    tune_flags = ["--set", "experimental.tune_mode=network"]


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
    res = {"val": fj["val"], "study_fixed_nhc": study(summary(os.path.join(src, "study_fixed_nhc")))}
    variants = [("motion_tuned", "tune_learned.json", [])]
    if not learned_only:
        variants.append(("fixed_tuned", "tune_fixed.json",
                         ["--set", "experimental.tune_mode=fixed",
                          "--set", f"experimental.tune_fixed_start_mps={fj['nhc_vframe_sigma_mps']}"]))
    for variant, rep, extra in variants:
        old = json.load(open(os.path.join(src, rep)))
        train = [a for d in old["train"] for a in ("--train", d)]
        model = os.path.join(dst, f"{variant}_{tag}.dkfm")
        report = os.path.join(dst, f"tune_{variant}_{tag}.json")
        base_model = os.path.join(src, "motion_tuned.dkfm" if network else "motion.dkfm")
        if augment:
            losses = [json.load(open(os.path.join(src, "train.json")))["best_val_loss"]]
            for k, (gb, ab) in enumerate(AUGMENT_LEVELS, 1):
                run(["motion", "train", "-c", base_cfg] + train + ["--val"] + old["val"] +
                    ["--layers", fj["net"], "--epochs", "30", "--set", f"experimental.train_augment_gyro_bias_radps={gb}",
                     "--set", f"experimental.train_augment_acc_bias_mps2={ab}", "-o", os.path.join(dst, f"motion_aug{k}.dkfm"), "--report",
                     os.path.join(dst, f"train_aug{k}.json")])
                losses.append(json.load(open(os.path.join(dst, f"train_aug{k}.json")))["best_val_loss"])
            level = min(range(len(losses)), key=losses.__getitem__)
            res["augment_val_losses"], res["augment_level"] = losses, level
            if level > 0:
                base_model = os.path.join(dst, f"motion_aug{level}.dkfm")
        run(["motion", "tune", "-c", tune_cfg, "--model", base_model] + train +
            ["--val"] + old["val"] + ["--set", f"experimental.tune_evaluations={cli.evaluations}"] + extra + tune_flags +
            ["-o", model, "--report", report], log=os.path.join(dst, f"tune_{variant}_{tag}.log"))
        new = json.load(open(report))
        key = "outage_score_m" if cli.mode == "outages" else "t_rel_pct"
        v = {"val_ordinary_t_rel": old["val_mean_t_rel_pct_best"], f"val_{tag}": new[f"val_mean_{key}_best"],
             f"train_{tag}_start": new[f"train_mean_{key}_start"], f"train_{tag}_best": new[f"train_mean_{key}_best"],
             "best": new["best"]}
        # Test drive: IMU only, and the outage study with GNSS; the ordinary runs come from the sweep.
        od = summary(os.path.join(src, f"imu_{variant}"))["odometry"]
        v["test_ordinary"], v["test_ordinary_r_rel"] = od["t_rel_pct"], od["r_rel_deg_per_100m"]
        v["study_ordinary"] = study(summary(os.path.join(src, f"study_{variant}")))
        imu = os.path.join(dst, f"imu_{variant}_{tag}")
        run(["ekf", "-c", base_cfg, "-d", data_of(test), "--imu-only", "--motion-model", model,
             "--motion-use", "nhc", "-o", imu] + run_flags)
        od = summary(imu)["odometry"]
        v["test_retuned"], v["test_retuned_r_rel"] = od["t_rel_pct"], od["r_rel_deg_per_100m"]
        st = os.path.join(dst, f"study_{variant}_{tag}")
        run(["ekf", "-c", base_cfg, "-d", data_of(test), "--motion-model", model, "--motion-use", "nhc",
             "-o", st] + run_flags)
        v["study_retuned"] = study(summary(st))
        if consider:
            v["chosen"] = "consider" if v["val_consider"] < v["val_ordinary_t_rel"] else "ordinary"
        if network:
            v["chosen"] = "network" if v["val_network"] < v["val_ordinary_t_rel"] else "ordinary"
        res[variant] = v
    res["wall_s"] = time.time() - t0
    print(f"{test}: done in {res['wall_s']:.0f} s", flush=True)
    return test, res


tests = sorted(d for d in os.listdir(root) if os.path.isfile(os.path.join(root, d, "fold.json")))
t_start = time.time()
with concurrent.futures.ThreadPoolExecutor(cli.jobs) as ex:
    results = dict(ex.map(fold, tests))
json.dump({"mode": cli.mode, "rate_hz": cli.rate, "wall_s": time.time() - t_start, "folds": results},
          open(os.path.join(out, "results.json"), "w"), indent=1)

VARIANTS = ["motion_tuned"] if learned_only else ["motion_tuned", "fixed_tuned"]
choice = consider or network
if augment:
    print("augmentation level chosen per fold (0: none):", {t: results[t]["augment_level"] for t in tests})
for variant in VARIANTS:
    print(f"\n{variant}: IMU-only t_rel % (r_rel deg/100 m)")
    if choice:
        print(f"| test drive | val: ordinary / {tag}-tuned | test ordinary | test {tag}-tuned | chosen | test chosen |")
        print("|---|---|---:|---:|---|---:|")
    else:
        print(f"| test drive | test ordinary tuned | test {tag}-tuned |")
        print("|---|---:|---:|")
    acc = []
    for t in tests:
        v = results[t][variant]
        a, b = v["test_ordinary"], v["test_retuned"]
        if choice:
            ch = b if v["chosen"] == tag else a
            acc.append([a, b, ch])
            print(f"| {t} | {v['val_ordinary_t_rel']:.2f} / {v['val_' + tag]:.2f} | {a:.2f} ({v['test_ordinary_r_rel']:.2f}) "
                  f"| {b:.2f} ({v['test_retuned_r_rel']:.2f}) | {v['chosen']} | {ch:.2f} |")
        else:
            acc.append([a, b])
            print(f"| {t} | {a:.2f} ({v['test_ordinary_r_rel']:.2f}) | {b:.2f} ({v['test_retuned_r_rel']:.2f}) |")
    m = np.mean(acc, axis=0)
    print("| **mean** | " + ("| " if choice else "") + " | ".join(f"{x:.2f}" for x in m[:2]) +
          (f" | | {m[2]:.2f} |" if choice else " |"))

print(f"\nOutage study with GNSS: median over the drives of the per-drive ratios of the median at the outage end")
for variant in VARIANTS:
    for L in (10, 20, 30, 60):
        def ratios(num, den):
            r = []
            for t in tests:
                a, b = num(results[t]).get(L), den(results[t]).get(L)
                if a and b:
                    r.append(a / b)
            return r
        r1 = ratios(lambda f: f[variant]["study_retuned"], lambda f: f[variant]["study_ordinary"])
        r2 = ratios(lambda f: f[variant]["study_retuned"], lambda f: f["study_fixed_nhc"])
        r3 = ratios(lambda f: f[variant]["study_ordinary"], lambda f: f["study_fixed_nhc"])
        if r1:
            print(f"{variant} {L} s over {len(r1)} drives: {tag}-tuned / ordinary tuned {np.median(r1):.2f}; "
                  f"{tag}-tuned / fixed NHC (IMU axes, grid) {np.median(r2):.2f}; ordinary tuned / fixed NHC {np.median(r3):.2f}")
