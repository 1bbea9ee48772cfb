#!/usr/bin/python3
"""How stable is the gate study's ratio of medians? (docs/gnss-integrity.md, section 8.)

For each configuration, runs `dkf ekf` with its defaults and with the gate, re-acquisition and noise
adaptation off (scripts/gnss_gate_study.sh's options), once with the shipped study and once with a dense
study (`--per-length N` outages per length over the same span; the `study:` section of a copy of the
configuration is replaced, nothing shipped changes), and prints per outage length:

- the shipped ratio (median with the defaults / median with the gate off),
- the dense study's ratio and its 90 % interval from a paired moving-block bootstrap over the outages
  (blocks as long as the outage, since neighbouring outages of the dense study overlap),
- the 90 % interval of a paired bootstrap over the shipped study's own outages,
- the range over the dense study's K phase subsamples (every K-th outage, K = N / shipped per_length):
  K studies laid out like the shipped one, shifted in time.

  tools/gnss_gate_sampling.py [--configs mems_0708,mems_0708_nhc,kitti_0034_100hz_nhc] [--per-length 100]
                              [--first-start S] [--last-end S] [--tag TAG] [--imu ARW,VRW,GB,AB[,TAU]]
                              [-- extra dkf ekf options, given to both runs]
With DKF_WAIT_WHILE=FILE it waits before each run while FILE exists. Writes results/gnss_gate_sampling/TAG/.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys

import numpy as np

from study_common import ROOT, split_dkf_args, wait_quiet, with_study

OFF = ["--set", "filter.innovation_gate_chi2=0", "--set", "filter.gnss_reacquire_drift_mps=0",
       "--set", "filter.gnss_reacquire_after_s=0", "--set", "filter.gnss_adapt_tau_s=0"]


def study_of(text):
    """The study: section's lengths, per_length and first_start_s (flow or block style)."""
    m = re.search(r"^study:(.*\n(?:  .*\n)*)", text, flags=re.M)
    s = m.group(1)
    lengths = [float(v) for v in re.search(r"lengths_s: \[([^\]]*)\]", s).group(1).split(",")]
    per = int(re.search(r"per_length: (\d+)", s).group(1))
    fs = re.search(r"first_start_s: ([\d.]+)", s)
    return lengths, per, float(fs.group(1)) if fs else 30.0


def run(cfg, out, extra):
    wait_quiet()
    cmd = [os.path.join(ROOT, "build", "dkf"), "ekf", "-c", cfg, "-o", out, *extra]
    with open(out + ".log", "w") as log:
        if subprocess.call(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT) != 0:
            sys.exit(f"dkf failed, see {out}.log")
    rows = list(csv.DictReader(open(os.path.join(out, "outage_study.csv"))))
    by = {}
    for r in rows:
        by.setdefault(float(r["length_s"]), []).append((float(r["start_s"]), float(r["horiz_end_m"])))
    return {k: np.array(sorted(v)) for k, v in by.items()}


def paired(d, o):
    """Default and gate-off errors of the same outages (same starts), in start order."""
    assert np.allclose(d[:, 0], o[:, 0])
    return d[:, 1], o[:, 1]


def block_bootstrap(a, b, block, n=4000, seed=1):
    rng = np.random.default_rng(seed)
    m = len(a)
    block = max(1, min(block, m))
    nb = int(np.ceil(m / block))
    out = np.empty(n)
    for i in range(n):
        starts = rng.integers(0, m - block + 1, nb)
        idx = np.concatenate([np.arange(s, s + block) for s in starts])[:m]
        out[i] = np.median(a[idx]) / np.median(b[idx])
    return np.percentile(out, [5, 95])


def main():
    argv, extra = split_dkf_args()
    ap = argparse.ArgumentParser()
    ap.add_argument("--configs", default="kitti_0034_100hz_nhc,mems_0708,mems_0708_nhc")
    ap.add_argument("--per-length", type=int, default=100)
    ap.add_argument("--first-start", type=float, help="replaces the configuration's study.first_start_s")
    ap.add_argument("--last-end", type=float, default=0.0)
    ap.add_argument("--tag", default="dense")
    ap.add_argument("--imu", help="ARW,VRW,gyro bias,acc bias[,bias tau]: replaces those keys of the imu: flow map (MEMS)")
    a = ap.parse_args(argv)
    top = os.path.join(ROOT, "results", "gnss_gate_sampling", a.tag)
    os.makedirs(top, exist_ok=True)
    cfgdir = os.path.join(top, "cfg")
    os.makedirs(cfgdir, exist_ok=True)
    res = {}
    print(f"{'configuration':22s} {'length':>6s} {'shipped':>7s} {'boot 90 %':>13s} {'dense':>6s} "
          f"{'block boot 90 %':>15s} {'phase subsamples (min, median, max)':>36s} {'n':>4s}")
    for c in a.configs.split(","):
        # The copies live elsewhere: paths relative to config/ (the MEMS drive's ../data) made absolute.
        text = re.sub(r"(path: )\.\./", rf"\g<1>{ROOT}/", open(os.path.join(ROOT, "config", c + ".yaml")).read())
        if a.imu:
            keys = ["arw_deg_sqrt_h", "vrw_mps_sqrt_h", "gyro_bias_deg_h", "acc_bias_mgal", "gyro_bias_tau_s", "acc_bias_tau_s"]
            vals = a.imu.split(",")
            vals += vals[4:5] if len(vals) == 5 else []  # one bias time constant for both
            for k, v in zip(keys, vals):
                text, n = re.subn(rf"^(imu: \{{(?:[^}}]*?, *)?{k}:) [^,}}]+", rf"\g<1> {v}", text, flags=re.M)
                if n != 1:
                    sys.exit(f"imu.{k}: not found once in config/{c}.yaml")
        lengths, per, first = study_of(text)
        if a.first_start is not None:
            first = a.first_start
        k = max(1, a.per_length // per)
        runs = {}
        for name, p in (("shipped", per), ("dense", a.per_length)):
            cfg = os.path.join(cfgdir, f"{a.tag}_{c}_{name}.yaml")
            open(cfg, "w").write(with_study(text, lengths, p, first, a.last_end))
            # The extra options go to both runs, but for those the gate-off run already sets (option, value pairs).
            pairs = list(zip(extra[::2], extra[1::2]))
            extra_off = [v for p in pairs if p[0] not in OFF[::2] for v in p]
            for mode, opts in (("default", extra), ("gateoff", OFF + extra_off)):
                runs[name, mode] = run(cfg, os.path.join(top, f"{c}_{name}_{mode}"), opts)
        for L in lengths:
            sd, so = paired(runs["shipped", "default"][L], runs["shipped", "gateoff"][L])
            dd, do = paired(runs["dense", "default"][L], runs["dense", "gateoff"][L])
            r_ship = np.median(sd) / np.median(so)
            boot_ship = block_bootstrap(sd, so, 1)
            r_dense = np.median(dd) / np.median(do)
            starts = runs["dense", "default"][L][:, 0]
            spacing = (starts[-1] - starts[0]) / max(len(starts) - 1, 1)
            block = int(np.ceil(L / spacing)) if spacing > 0 else 1
            boot_dense = block_bootstrap(dd, do, block)
            phases = [np.median(dd[j::k]) / np.median(do[j::k]) for j in range(k)]
            res.setdefault(c, {})[f"{L:g}"] = {
                "shipped_ratio": r_ship, "shipped_boot90": list(boot_ship), "dense_ratio": r_dense,
                "dense_block_boot90": list(boot_dense), "dense_n": len(dd), "block": block,
                "phases": phases, "dense_median_default_m": float(np.median(dd)),
                "dense_median_gateoff_m": float(np.median(do)),
                "shipped_median_default_m": float(np.median(sd)), "shipped_median_gateoff_m": float(np.median(so)),
                "phase_share_above_1.05": float(np.mean(np.array(phases) > 1.05))}
            print(f"{c:22s} {L:6.0f} {r_ship:7.2f} {boot_ship[0]:6.2f}-{boot_ship[1]:5.2f} {r_dense:6.2f} "
                  f"{boot_dense[0]:8.2f}-{boot_dense[1]:5.2f}   {min(phases):10.2f} {np.median(phases):6.2f} "
                  f"{max(phases):6.2f} ({np.mean(np.array(phases) > 1.05) * 100:3.0f} % > 1.05) {len(dd):4d}",
                  flush=True)
    json.dump(res, open(os.path.join(top, "sampling.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
