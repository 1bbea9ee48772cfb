#!/usr/bin/python3
"""Issue 25 item 4: fixed constraint, offline learned, online-adapted, both, and the oracles, side by side
(docs/results/issue25_comparison.md).

Stages (each skips what its output already holds, so a stage can be resumed; work files in --work):

  tools/issue25_compare.py train   the leave-one-out fold models again: scripts/motion_loo.sh's step 1 with
      the network that fold kept (docs/results/motion_loo.json; the sweep did not keep its models), printed
      beside the sweep's best validation loss (10 min on 2 shared cores, both rates)
  tools/issue25_compare.py tune    their calibration through the filter, step 3 for the learned sigmas
      (dkf motion tune on the seven training drives, 100 evaluations; --rates 100 took 13 min)
  tools/issue25_compare.py run     what the existing JSON outputs lack (3 min): per fold, the outage study
      with motion_adapt on (fixed constraint, learned, learned tuned), the learned models' own runs without
      it (to compare like with like), the oracles with their p95 (dkf eval oracle), IMU-only runs scored on
      the odometry sequence's frame range (dkf eval odometry --frames); the MEMS drive's own model, with
      and without adaptation, the shipped model with it, the NED-velocity oracle
  tools/issue25_compare.py report  docs/results/issue25_comparison.json and _tables.md, with the re-runs
      checked against the published runs they repeat

  [--work results/issue25] [--rates 100,10] [--out docs/results/issue25_comparison]

Reused, not re-run: docs/results/motion_loo.json (fixed, fixed tuned, learned, learned tuned per fold),
docs/results/online_adaptation.json and shipped_motion_model.json (MEMS drive). DKF=path overrides build/dkf.
Nothing is chosen on a tested drive: every setting comes from the fold's own choices, or from
online_adaptation.md's validation drive (2011_10_03_drive_0047, left out of the means).
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

from study_common import ROOT

DRIVES = ["2011_09_30_drive_0016", "2011_09_30_drive_0018", "2011_09_30_drive_0020", "2011_09_30_drive_0027",
          "2011_09_30_drive_0034", "2011_10_03_drive_0027", "2011_10_03_drive_0034", "2011_10_03_drive_0042",
          "2011_10_03_drive_0047"]
LENGTHS = ["10", "20", "30", "60"]
EPOCHS = 30  # scripts/motion_loo.sh's default


def dkf_path():
    return os.environ.get("DKF", os.path.join(ROOT, "build", "dkf"))


def dkf(*args, log=None):
    r = subprocess.run(["nice", dkf_path(), *args], cwd=ROOT, capture_output=True, text=True)
    if log:
        open(log, "w").write(r.stdout + r.stderr)
    if r.returncode:
        raise SystemExit(f"issue25_compare.py: dkf {' '.join(args)} failed:\n{r.stderr}")
    return r.stdout


def data_of(rate, drive):
    return (f"data/kitti/extract_100hz/{drive}_extract.csv" if rate == 100
            else f"data/kitti/raw_sync/{drive}_oxts")


def sweep():
    return json.load(open(os.path.join(ROOT, "docs", "results", "motion_loo.json")))


def fold_dir(work, rate, drive):
    return os.path.join(work, f"{rate}hz", drive)


def train(work, rates):
    sw = sweep()
    n = len(DRIVES)
    for rate in rates:
        cfg = f"config/motion/kitti_{rate}hz.yaml"
        for fold in sw["folds"][f"{rate}hz"]:
            i = DRIVES.index(fold["drive"])
            val = DRIVES[(i + 1) % n]
            assert val == fold["val"], (fold["drive"], val, fold["val"])
            d = fold_dir(work, rate, fold["drive"])
            model = os.path.join(d, "motion.dkfm")
            if os.path.exists(model):
                continue
            os.makedirs(d, exist_ok=True)
            args = ["motion", "train", "-c", cfg]
            for k in range(n):
                if k not in (i, (i + 1) % n):
                    args += ["--train", data_of(rate, DRIVES[k])]
            args += ["--val", data_of(rate, val), "--layers", fold["net"], "-o", model + ".tmp",
                     "--report", os.path.join(d, "train.json"), "--epochs", str(EPOCHS)]
            dkf(*args, log=os.path.join(d, "train.log"))
            os.replace(model + ".tmp", model)
            got = json.load(open(os.path.join(d, "train.json")))["best_val_loss"]
            print(f"{rate} Hz {fold['drive']}: best validation loss {got:.6g} (sweep {fold['train']['best_val_loss']:.6g})",
                  flush=True)


def tune(work, rates, evaluations):
    """scripts/motion_loo.sh step 3's calibration of the learned sigmas (dkf motion tune on the seven training
    drives), per fold whose model exists; the sweep's tuned models were not kept either."""
    sw = sweep()
    n = len(DRIVES)
    for rate in rates:
        cfg = f"config/motion/kitti_{rate}hz.yaml"
        for fold in sw["folds"][f"{rate}hz"]:
            i = DRIVES.index(fold["drive"])
            d = fold_dir(work, rate, fold["drive"])
            model, tuned = os.path.join(d, "motion.dkfm"), os.path.join(d, "motion_tuned.dkfm")
            if os.path.exists(tuned) or not os.path.exists(model):
                continue
            args = ["motion", "tune", "-c", cfg, "--model", model]
            for k in range(n):
                if k not in (i, (i + 1) % n):
                    args += ["--train", data_of(rate, DRIVES[k])]
            args += ["--val", data_of(rate, fold["val"]), "--set", f"experimental.tune_evaluations={evaluations}", "-o", tuned + ".tmp",
                     "--report", os.path.join(d, "tune_learned.json")]
            dkf(*args, log=os.path.join(d, "tune_learned.log"))
            os.replace(tuned + ".tmp", tuned)
            got = json.load(open(os.path.join(d, "tune_learned.json")))
            print(f"{rate} Hz {fold['drive']}: tuned, training t_rel {got['train_mean_t_rel_pct_best']:.4g} % "
                  f"(sweep {fold['tune_learned']['train_mean_t_rel_pct_best']:.4g} %)", flush=True)


# KITTI odometry sequences in the repository's drives: (sequence, first frame, last frame) of the
# raw drive's 10 Hz frames (the odometry devkit's mapping, ../shared/notes/anchors-learned-motion.md).
SEQUENCES = {"2011_10_03_drive_0027": ("00", 0, 4540), "2011_10_03_drive_0042": ("01", 0, 1100),
             "2011_10_03_drive_0034": ("02", 0, 4660), "2011_09_30_drive_0016": ("04", 0, 270),
             "2011_09_30_drive_0018": ("05", 0, 2760), "2011_09_30_drive_0020": ("06", 0, 1100),
             "2011_09_30_drive_0027": ("07", 0, 1100), "2011_09_30_drive_0034": ("10", 0, 1200)}
ORACLES = ["lateral", "velocity", "velocity_heading", "ned_velocity"]
ORACLE_SIGMA_MPS = 0.05  # docs/results/oracle_bounds.json's
MEMS_CFG = "config/mems_0708_nhc.yaml"
ADAPT = ["--set", "motion_adapt.enabled=true"]  # the defaults, chosen on 0047 (online_adaptation.md)


def study(folder):
    j = json.load(open(os.path.join(folder, "summary.json")))
    return {str(int(x["length_s"])): {"median": x["median_horiz_end_m"], "p95": x.get("p95_horiz_end_m")}
            for x in j["outage_study"]}


def once(out, *args):
    """dkf ARGS -o OUT unless OUT/summary.json exists."""
    if not os.path.exists(os.path.join(out, "summary.json")):
        dkf(*args, "-o", out)
    return out


def odometry(out, cfg, data, frames=None):
    js = os.path.join(out, "odometry_frames.json" if frames else "odometry.json")
    if not os.path.exists(js):
        args = ["eval", "odometry", "-s", os.path.join(out, "solution.csv"), "-c", cfg, "-d", data, "--json", js]
        if frames:
            args += ["--frames", f"{frames[0]}-{frames[1]}"]
        dkf(*args)
    j = json.load(open(js))
    return {"t_rel_pct": j["t_rel_pct"], "r_rel_deg_per_100m": j["r_rel_deg_per_100m"], "segments": j["segments"],
            "path_m": j["path_length_m"]}


def sync_offset_frames(drive):
    """Sync frame 0 of a drive in 10 Hz frames of its 100 Hz extract stream (which starts 0.4-0.6 s earlier):
    the extract's header gives its first row's time of day, the sync folder's timestamps.txt frame 0's."""
    head = open(os.path.join(ROOT, data_of(100, drive))).read(4000)
    t0 = float(re.search(r"t0 = ([0-9.]+) s of day", head).group(1))
    first = open(os.path.join(ROOT, "data", "kitti", "raw_sync", f"{drive}_oxts", "timestamps.txt")).readline()
    h, m, sec = first.split()[1].split(":")
    return round((int(h) * 3600 + int(m) * 60 + float(sec) - t0) * 10.0)


def learned_args(fold, model):
    return ["--motion-model", model, "--motion-use", fold["learned_use"],
            "--set", f"motion.speed_sigma_scale={fold['speed_sigma_scale']:g}"]


def run_kitti(work, rate):
    cfg = f"config/motion/kitti_{rate}hz.yaml"
    rows = []
    for fold in sweep()["folds"][f"{rate}hz"]:
        drive, nhc = fold["drive"], fold["nhc_sigma_mps"]
        d, data = fold_dir(work, rate, drive), data_of(rate, drive)
        model = os.path.join(d, "motion.dkfm")
        base = ["ekf", "-c", cfg, "-d", data]
        row = {"drive": drive, "val": fold["val"], "nhc_sigma_mps": nhc}
        row["adapted"] = study(once(os.path.join(d, "study_adapted"), *base, "--nhc", f"{nhc:g}", *ADAPT))
        row["learned_retrained"] = study(once(os.path.join(d, "study_learned"), *base, *learned_args(fold, model)))
        row["learned_adapted"] = study(once(os.path.join(d, "study_learned_adapted"), *base,
                                            *learned_args(fold, model), *ADAPT))
        tuned = os.path.join(d, "motion_tuned.dkfm")
        if os.path.exists(tuned):
            row["learned_tuned_here"] = study(once(os.path.join(d, "study_tuned"), *base, "--motion-model", tuned,
                                                   "--motion-use", "nhc"))
            row["learned_tuned_adapted"] = study(once(os.path.join(d, "study_tuned_adapted"), *base,
                                                      "--motion-model", tuned, "--motion-use", "nhc", *ADAPT))
        for k in ORACLES:
            row[k] = study(once(os.path.join(d, f"oracle_{k}"), "eval", "oracle", "-c", cfg, "-d", data,
                                "--oracle", k, "--sigma", f"{ORACLE_SIGMA_MPS:g}",
                                "--set", f"filter.nhc_sigma_mps={nhc:g}"))
        seq = SEQUENCES.get(drive)
        frames = None
        if seq:
            k = sync_offset_frames(drive) if rate == 100 else 0
            frames = (seq[1] + k, seq[2] + k)
            row["frames_in_stream"] = list(frames)
        variants = {"fixed": ["--nhc", f"{nhc:g}"], "learned_retrained": learned_args(fold, model)}
        if os.path.exists(tuned):
            variants["learned_tuned"] = ["--motion-model", tuned, "--motion-use", "nhc"]
        row["imu_only"] = {}
        for name, extra in variants.items():
            out = once(os.path.join(d, f"imu_{name}"), *base, "--imu-only", "--no-study", *extra)
            own = json.load(open(os.path.join(out, "summary.json")))["odometry"]["t_rel_pct"]
            row["imu_only"][name] = {"run": own, "whole": odometry(out, cfg, data),
                                     "frames": odometry(out, cfg, data, frames) if seq else None}
        rows.append(row)
        print(f"{rate} Hz {drive} done", flush=True)
    return rows


def run_mems(work):
    d = os.path.join(work, "mems")
    os.makedirs(d, exist_ok=True)
    ref_dir = once(os.path.join(d, "gnss_reference"), "ekf", "-c", MEMS_CFG, "--outages", "none", "--no-study")
    ref = os.path.join(ref_dir, "solution.csv")
    own = os.path.join(d, "own.dkfm")
    if not os.path.exists(own):  # scripts/shipped_model_check.sh's "own" model of this drive
        dkf("motion", "train", "-c", MEMS_CFG, "--train", "@40:290", "--val", "@290:344", "--reference-solution",
            ref, "-o", own + ".tmp", "--report", os.path.join(d, "own_train.json"), log=os.path.join(d, "own_train.log"))
        os.replace(own + ".tmp", own)
    base = ["ekf", "-c", MEMS_CFG]
    row = {"own": study(once(os.path.join(d, "study_own"), *base, "--motion-model", own)),
           "own_adapted": study(once(os.path.join(d, "study_own_adapted"), *base, "--motion-model", own, *ADAPT)),
           "shipped_adapted": study(once(os.path.join(d, "study_shipped_adapted"), *base, "--motion-model",
                                         "kitti_car_100hz", *ADAPT)),
           "ned_velocity": study(once(os.path.join(d, "oracle_ned_velocity"), "eval", "oracle", "-c", MEMS_CFG,
                                      "--oracle", "ned_velocity", "--sigma", f"{ORACLE_SIGMA_MPS:g}"))}
    return row


def run(work, rates):
    res = {}
    for rate in rates:
        res[f"{rate}hz"] = run_kitti(work, rate)
    res["mems"] = run_mems(work)
    json.dump(res, open(os.path.join(work, "runs.json"), "w"), indent=1)


# AI-IMU's per-sequence t_rel (%), as quoted in ../shared/notes/anchors-learned-motion.md (not checked at
# the paper: the stored copy of it gives the abstract's 1.10 % mean only); 00, 02, 05 are not in its mean.
AI_IMU_T_REL_PCT = {"00": 7.40, "01": 1.11, "02": 2.85, "04": 0.35, "05": 2.76, "06": 0.97, "07": 0.84, "10": 0.98}
AI_IMU_MEAN_SET = ["01", "04", "06", "07", "10"]
VALIDATION_OF_ADAPT = "2011_10_03_drive_0047"  # motion_adapt's settings were chosen on it


def geo_mean(xs):
    xs = [x for x in xs if x is not None and x > 0 and math.isfinite(x)]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else None


def fmt(x, d=2):
    return "–" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{d}f}"


def from_sweep(entry):
    return {L: {"median": v["median"], "p95": v.get("p95")} for L, v in entry.items()}


def kitti_rows(rate, runs):
    """Per test drive, every method's {length: {median, p95}}; sources named in METHODS."""
    sw = {f["drive"]: f for f in sweep()["folds"][f"{rate}hz"]}
    out = []
    for r in runs[f"{rate}hz"]:
        f = sw[r["drive"]]
        row = {"drive": r["drive"], "fixed": from_sweep(f["study_fixed_nhc"]),
               "fixed_tuned": from_sweep(f["study_fixed_tuned"]), "learned": from_sweep(f["study_learned"]),
               "learned_tuned": from_sweep(f["study_motion_tuned"])}
        for k in ["adapted", "learned_retrained", "learned_adapted", "learned_tuned_here", "learned_tuned_adapted",
                  *ORACLES]:
            if k in r:
                row[k] = r[k]
        out.append(row)
    return out


METHODS = [
    ("fixed", "fixed constraint, sigma chosen on the fold's validation drive", "motion_loo.json study_fixed_nhc"),
    ("fixed_tuned", "fixed constraint, two sigmas tuned through the filter on the training drives",
     "motion_loo.json study_fixed_tuned"),
    ("learned", "offline learned, as trained (the fold's model)", "motion_loo.json study_learned"),
    ("learned_tuned", "offline learned, calibration tuned on the training drives", "motion_loo.json study_motion_tuned"),
    ("adapted", "online-adapted (fixed constraint + motion_adapt, defaults)", "re-run here"),
    ("learned_retrained", "offline learned, as trained, model retrained here", "re-run here"),
    ("learned_adapted", "learned (retrained) + online-adapted", "re-run here"),
    ("learned_tuned_here", "offline learned, tuned here (dkf motion tune again)", "re-run here"),
    ("learned_tuned_adapted", "learned, tuned here + online-adapted", "re-run here"),
    ("lateral", "oracle (a): lateral + vertical body velocity", "re-run here (dkf eval oracle)"),
    ("velocity", "oracle (b): full body velocity", "re-run here"),
    ("velocity_heading", "oracle (c): (b) + heading at outage start", "re-run here"),
    ("ned_velocity", "floor: NED velocity", "re-run here"),
]


def aggregate(rows, key):
    """Per length: geometric mean over drives of the median and p95, and of their ratios to fixed, on the
    drives that have the length for both (the same drive set for every method)."""
    out = {}
    for L in LENGTHS:
        both = [r for r in rows if key in r and L in r[key] and L in r["fixed"]]
        if not both:
            continue
        g = {s: geo_mean([r[key][L][s] for r in both]) for s in ("median", "p95")}
        rat = {s: geo_mean([r[key][L][s] / r["fixed"][L][s] for r in both]) for s in ("median", "p95")}
        out[L] = {"median_m": g["median"], "p95_m": g["p95"], "median_ratio": rat["median"],
                  "p95_ratio": rat["p95"], "drives": len(both)}
    return out


def gap_closed(agg, key):
    """(fixed - method) / (fixed - oracle b) per length, on the geometric means of the medians."""
    out = {}
    for L in LENGTHS:
        if L not in agg.get(key, {}) or L not in agg["velocity"]:
            continue
        f, m, b = agg["fixed"][L]["median_m"], agg[key][L]["median_m"], agg["velocity"][L]["median_m"]
        out[L] = (f - m) / (f - b) if f > b else None
    return out


def report(work, out_base):
    runs = json.load(open(os.path.join(work, "runs.json")))
    res = {"sources": {k: src for k, _, src in METHODS}, "kitti": {}, "odometry": {}, "mems": {}}
    md = ["# Issue 25 item 4: fixed constraint, learned, online-adapted, both, and the oracles", "",
          "Generated by `tools/issue25_compare.py report` (see its docstring for the stages). Horizontal error at "
          "the outage end, m: per length the geometric mean over the test drives of each drive's median and p95, and "
          "(in brackets) the geometric mean of the per-drive ratio to the fixed constraint. Test drives: each "
          "leave-one-out fold's test drive, with the fold's own choices (validation drive = the next one in the list); "
          f"{VALIDATION_OF_ADAPT} is left out of these means because the adaptation's settings were chosen on it; "
          "2011_09_30_drive_0016 has no outages (30 s long).", ""]
    for rate in (100, 10):
        if f"{rate}hz" not in runs:
            continue
        rows = [r for r in kitti_rows(rate, runs) if r["drive"] != VALIDATION_OF_ADAPT]
        agg = {k: aggregate(rows, k) for k, _, _ in METHODS if any(k in r for r in rows)}
        gaps = {k: gap_closed(agg, k) for k in agg if k not in ORACLES and k != "fixed"}
        res["kitti"][f"{rate}hz"] = {"per_drive": kitti_rows(rate, runs), "aggregate": agg, "gap_to_oracle_b_closed": gaps}
        md += [f"## KITTI {rate} Hz, leave-one-out test drives (config/motion/kitti_{rate}hz.yaml)", "",
               "| method | source | " + " | ".join(f"{L} s median | {L} s p95" for L in LENGTHS) + " |",
               "|---|---|" + "---|---|" * len(LENGTHS)]
        for k, name, src in METHODS:
            if k not in agg:
                continue
            cells = []
            for L in LENGTHS:
                a = agg[k].get(L)
                cells += ["–", "–"] if a is None else [f"{fmt(a['median_m'])} ({fmt(a['median_ratio'])})",
                                                      f"{fmt(a['p95_m'])} ({fmt(a['p95_ratio'])})"]
            nd_k = sorted({a["drives"] for a in agg[k].values()})
            note = "" if all(agg[k][L]["drives"] == agg["fixed"][L]["drives"] for L in agg[k]) else \
                f" ({'/'.join(map(str, nd_k))} drives only)"
            md.append(f"| {name}{note} | {src} | " + " | ".join(cells) + " |")
        nd = {L: agg["fixed"][L]["drives"] for L in agg["fixed"]}
        md += ["", "Drives per length: " + ", ".join(f"{L} s: {n}" for L, n in nd.items()) + ".", "",
               "Fraction of the gap to oracle (b) closed, (fixed - method) / (fixed - oracle b), on the geometric "
               "means of the medians:", "", "| method | " + " | ".join(f"{L} s" for L in LENGTHS) + " |",
               "|---|" + "---|" * len(LENGTHS)]
        for k, name, _ in METHODS:
            if k in gaps:
                md.append(f"| {name} | " + " | ".join(fmt(gaps[k].get(L)) for L in LENGTHS) + " |")
        # The goal's other baseline: the fixed constraint tuned through the filter like the learned one.
        vs_ft = {}
        for k in ("learned", "learned_tuned", "learned_tuned_here", "learned_tuned_adapted"):
            vs_ft[k] = {}
            for L in LENGTHS:
                both = [r for r in rows if k in r and L in r[k] and L in r["fixed_tuned"]]
                vs_ft[k][L] = geo_mean([r[k][L]["median"] / r["fixed_tuned"][L]["median"] for r in both]) if both else None
        res["kitti"][f"{rate}hz"]["median_ratio_to_fixed_tuned"] = vs_ft
        md += ["", "Against the fixed constraint tuned through the filter the same way (geometric mean of the per-drive "
               "median ratios):", "", "| method | " + " | ".join(f"{L} s" for L in LENGTHS) + " |",
               "|---|" + "---|" * len(LENGTHS)]
        for k, name, _ in METHODS:
            if k in vs_ft and any(v is not None for v in vs_ft[k].values()):
                md.append(f"| {name} | " + " | ".join(fmt(vs_ft[k][L]) for L in LENGTHS) + " |")
        # Re-runs against the published runs they repeat: the largest difference of a median (m).
        checks = []
        ob = {r["drive"]: r for r in json.load(open(os.path.join(ROOT, "docs", "results", "oracle_bounds.json")))["rates"][str(rate)]}
        diffs = [abs(r[k][L]["median"] - ob[r["drive"]][k][L]) for r in kitti_rows(rate, runs) for k in ORACLES
                 if r["drive"] in ob for L in ob[r["drive"]][k] if L in r[k]]
        checks.append(("the oracles against docs/results/oracle_bounds.json", max(diffs) if diffs else None))
        diffs = [abs(r["learned_retrained"][L]["median"] - r["learned"][L]["median"]) for r in kitti_rows(rate, runs)
                 for L in r["learned"] if L in r["learned_retrained"]]
        checks.append(("the retrained models' learned runs against the sweep's", max(diffs) if diffs else None))
        if rate == 100:
            oa = {r["drive"]: r for r in json.load(open(os.path.join(ROOT, "docs", "results", "online_adaptation.json")))["kitti"]}
            diffs = [abs(r["adapted"][L]["median"] - oa[r["drive"]]["adapted"][L]["median"]) for r in kitti_rows(rate, runs)
                     if r["drive"] in oa for L in oa[r["drive"]]["adapted"] if L in r["adapted"]]
            checks.append(("the adapted runs against docs/results/online_adaptation.json", max(diffs) if diffs else None))
            diffs = [abs(r["learned_tuned_here"][L]["median"] - r["learned_tuned"][L]["median"]) for r in kitti_rows(rate, runs)
                     if "learned_tuned_here" in r for L in r["learned_tuned"] if L in r["learned_tuned_here"]]
            checks.append(("the models tuned here against the sweep's tuned runs", max(diffs) if diffs else None))
        res["kitti"][f"{rate}hz"]["rerun_checks_max_median_diff_m"] = {n: v for n, v in checks}
        md += ["", "Re-runs against the published runs they repeat (largest difference of a median, m): "
               + "; ".join(f"{n}: {fmt(v, 3)}" for n, v in checks) + "."]
        md += ["", f"Per drive, 30 s and 60 s medians (m):", "",
               "| drive | L | fixed | learned | learned tuned | adapted | learned (retrained) | learned + adapted | "
               "(a) | (b) | (c) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in kitti_rows(rate, runs):
            for L in ("30", "60"):
                if L not in r["fixed"]:
                    continue
                md.append(f"| {r['drive']} | {L} s | " + " | ".join(
                    fmt(r[k][L]["median"]) if k in r and L in r[k] else "–"
                    for k in ["fixed", "learned", "learned_tuned", "adapted", "learned_retrained", "learned_adapted",
                              "lateral", "velocity", "velocity_heading"]) + " |")
        md.append("")
    # The odometry frame ranges (100 Hz).
    if "100hz" in runs:
        sw = {f["drive"]: f for f in sweep()["folds"]["100hz"]}
        md += ["## IMU-only t_rel (%) at 100 Hz on the odometry sequences' frame ranges", "",
               "Each drive's fold (its model never saw it); IMU only from the reference's first state (every "
               "sequence here starts at frame 0, so no GNSS is used: 'GNSS until the range starts' is none); "
               "`dkf eval odometry --frames FIRST-LAST` on the run's solution.csv, the range moved by the 4-6 frames "
               "(0.43-0.60 s) by which the 100 Hz stream starts before the sync frames (the stream's header and the "
               "sync folder's timestamps.txt; frames_in_stream in the JSON). Whole drive: the run's own figure "
               "(its summary.json, as the sweep measured it; `dkf eval odometry` on the whole solution.csv gives the "
               "same figure, whole_eval_t_rel_pct in the JSON), and the sweep's (motion_loo.json).", "",
               "| seq | drive | frames | fixed | learned (retrained) | learned tuned (here) | AI-IMU | whole drive: fixed | "
               "learned (retrained) | learned (sweep) | learned tuned (sweep) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        od = []
        for r in runs["100hz"]:
            seq = SEQUENCES.get(r["drive"])
            f = sw[r["drive"]]
            io = r["imu_only"]
            e = {"drive": r["drive"], "sequence": seq[0] if seq else None, "frames": list(seq[1:]) if seq else None,
                 "frames_t_rel_pct": {k: v["frames"]["t_rel_pct"] if v["frames"] else None for k, v in io.items()},
                 "whole_t_rel_pct": {k: v["run"] for k, v in io.items()},
                 "whole_eval_t_rel_pct": {k: v["whole"]["t_rel_pct"] for k, v in io.items()},
                 "sweep_whole_t_rel_pct": {"fixed": f["imu_fixed_nhc"]["t_rel_pct"],
                                           "learned": f["imu_learned_chosen"]["t_rel_pct"],
                                           "learned_tuned": f["imu_motion_tuned"]["t_rel_pct"]},
                 "ai_imu_t_rel_pct": AI_IMU_T_REL_PCT.get(seq[0]) if seq else None}
            od.append(e)
            ft, wt = e["frames_t_rel_pct"], e["whole_t_rel_pct"]
            md.append(f"| {e['sequence'] or '–'} | {r['drive']} | {'-'.join(map(str, e['frames'])) if seq else '–'} | "
                      f"{fmt(ft.get('fixed'))} | {fmt(ft.get('learned_retrained'))} | {fmt(ft.get('learned_tuned'))} | "
                      f"{fmt(e['ai_imu_t_rel_pct'])} | {fmt(wt.get('fixed'))} | {fmt(wt.get('learned_retrained'))} | "
                      f"{fmt(e['sweep_whole_t_rel_pct']['learned'])} | {fmt(e['sweep_whole_t_rel_pct']['learned_tuned'])} |")

        def mean(xs):
            xs = [x for x in xs if x is not None]
            return sum(xs) / len(xs) if xs else None
        seqs = [e for e in od if e["sequence"]]
        means = {}
        for label, sel in (("all eight sequences", seqs), ("AI-IMU's mean set (01 04 06 07 10)",
                                                           [e for e in seqs if e["sequence"] in AI_IMU_MEAN_SET])):
            means[label] = {k: mean([e["frames_t_rel_pct"].get(k) for e in sel]) for k in ("fixed", "learned_retrained", "learned_tuned")}
            means[label]["ai_imu"] = mean([e["ai_imu_t_rel_pct"] for e in sel])
            md.append(f"| mean, {label} | | | {fmt(means[label]['fixed'])} | {fmt(means[label]['learned_retrained'])} | "
                      f"{fmt(means[label]['learned_tuned'])} | {fmt(means[label]['ai_imu'])} | | | | |")
        whole = {k: mean([e["whole_t_rel_pct"].get(k) for e in od]) for k in ("fixed", "learned_retrained", "learned_tuned")}
        whole.update({f"sweep_{k}": mean([e["sweep_whole_t_rel_pct"][k] for e in od]) for k in ("fixed", "learned", "learned_tuned")})
        md += [f"| mean, whole drives (all nine folds) | | | | | | | {fmt(whole['fixed'])} | {fmt(whole['learned_retrained'])} | "
               f"{fmt(whole['sweep_learned'])} | {fmt(whole['sweep_learned_tuned'])} |", ""]
        res["odometry"] = {"per_drive": od, "frame_range_means": means, "whole_drive_means": whole}
    m = runs["mems"]
    sh = json.load(open(os.path.join(ROOT, "docs", "results", "shipped_motion_model.json")))["mems_0708"]
    ad = json.load(open(os.path.join(ROOT, "docs", "results", "online_adaptation.json")))["mems"]
    conv = lambda st: {L: {"median": v["median_m"], "p95": v["p95_m"]} for L, v in st.items()}
    mrows = [("fixed constraint (config/mems_0708_nhc.yaml, 0.1 m/s chosen on the training part)", ad["fixed"], "online_adaptation.json"),
             ("shipped KITTI model kitti_car_100hz", conv(sh["learned"]["study"]), "shipped_motion_model.json"),
             ("own model, trained on [40, 290) s", conv(sh["own"]["study"]), "shipped_motion_model.json"),
             ("own model, tuned on [40, 290) s", conv(sh["own_tuned"]["study"]), "shipped_motion_model.json"),
             ("own model, retrained here", m["own"], "re-run here"),
             ("online-adapted (fixed + motion_adapt)", ad["adapted"], "online_adaptation.json"),
             ("shipped KITTI model + adapted", m["shipped_adapted"], "re-run here"),
             ("own model (retrained) + adapted", m["own_adapted"], "re-run here"),
             ("floor: NED velocity oracle", m["ned_velocity"], "re-run here")]
    md += ["## MEMS drive, test part (outages from 350 s, 10 per length)", "",
           "Oracles (a)-(c) need the reference's attitude, which the drive's RTK track does not have: only the NED "
           "velocity floor. Median / p95 (m) and p95 / the fixed constraint's p95.", "",
           "| method | source | 10 s | 20 s | 30 s | p95 ratio 20 s | p95 ratio 30 s |", "|---|---|---|---|---|---|---|"]
    fx = mrows[0][1]
    for name, st, src in mrows:
        res["mems"][name] = {"study": st, "source": src}
        md.append(f"| {name} | {src} | " + " | ".join(f"{fmt(st[L]['median'])} / {fmt(st[L]['p95'])}" for L in ("10", "20", "30"))
                  + " | " + " | ".join(fmt(st[L]["p95"] / fx[L]["p95"]) for L in ("20", "30")) + " |")
    md.append("")
    json.dump(res, open(out_base + ".json", "w"), indent=1)
    open(out_base + "_tables.md", "w").write("\n".join(md) + "\n")
    print("\n".join(md))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("stage", choices=["train", "tune", "run", "report"])
    ap.add_argument("--work", default=os.path.join(ROOT, "results", "issue25"))
    ap.add_argument("--rates", default="100,10")
    ap.add_argument("--evaluations", type=int, default=100, help="tune: as the sweep's reports say it ran")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "results", "issue25_comparison"))
    a = ap.parse_args()
    rates = [int(r) for r in a.rates.split(",")]
    if a.stage == "train":
        train(a.work, rates)
    elif a.stage == "tune":
        tune(a.work, rates, a.evaluations)
    elif a.stage == "run":
        run(a.work, rates)
    else:
        report(a.work, a.out)


if __name__ == "__main__":
    main()
