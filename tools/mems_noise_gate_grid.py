#!/usr/bin/python3
"""The MEMS drive's IMU noise raised instead of widening R (docs/gnss-integrity.md, section 8).

For every setting of a grid of the MEMS IMU noise (ARW, VRW, gyro and accelerometer bias sigmas), runs
`dkf ekf` on copies of config/mems_0708.yaml and mems_0708_nhc.yaml with the `imu:` keys replaced, the GNSS
noise adaptation off (--set filter.gnss_adapt_tau_s=0, gate and re-acquisition as shipped), GNSS throughout and an outage
study restricted to the training part (study.last_end_s 325, first_start_s 60), and prints, from the rows of
gnss_innovations.csv before 325 s: the position NIS / 3, the share of RTK fixes (Q = 1) rejected, and the
training-part outage medians. The rule (fixed before the test part was looked at): in both configurations
RTK fixes rejected < 1 % and NIS / 3 within 0.7-1.5 on the training part, then the smallest geometric mean of
the six training-part medians (10, 20, 30 s x both configurations).

  tools/mems_noise_gate_grid.py [--arw 3,6,12,25] [--vrw 0.2,0.5,1,2,4] [--gyro-bias 100,500]
                                [--acc-bias 5000,20000] [--per-length 30] [--tag grid] [-- dkf ekf options]
With DKF_WAIT_WHILE=FILE it waits before each run while FILE exists. Writes results/mems_noise_gate/TAG/ and
results/mems_noise_gate/TAG.json.
"""
import argparse
import csv
import itertools
import json
import math
import os
import re
import subprocess
import sys

from study_common import ROOT, split_dkf_args, wait_quiet, with_study

SPLIT_S = 325.0


def config_text(c, imu, per_length, first, last_end, lengths):
    t = open(os.path.join(ROOT, "config", c + ".yaml")).read()
    t = re.sub(r"(path: )\.\./", rf"\g<1>{ROOT}/", t)
    t, n = re.subn(r"^imu: \{[^}]*\}", "imu: {" + ", ".join(f"{k}: {v:g}" for k, v in imu.items()) + "}", t,
                   flags=re.M)
    if n != 1:
        sys.exit(f"imu: not found once in config/{c}.yaml")
    return with_study(t, [float(v) for v in lengths.split(",")], per_length, first, last_end)


def training_counts(run_dir, split=SPLIT_S):
    nis, rtk, rej = [], 0, 0
    for r in csv.DictReader(open(os.path.join(run_dir, "gnss_innovations.csv"))):
        if r["kind"] != "position" or float(r["time_s"]) >= split:
            continue
        nis.append(float(r["nis"]))
        if r["quality"] == "1":
            rtk += 1
            rej += r["result"] == "rejected"
    return sum(nis) / len(nis) / 3.0, 100.0 * rej / max(rtk, 1), rtk, rej


def main():
    argv, extra = split_dkf_args()
    ap = argparse.ArgumentParser()
    ap.add_argument("--arw", default="3,6,12,25")
    ap.add_argument("--vrw", default="0.2,0.5,1,2,4")
    ap.add_argument("--gyro-bias", default="100,500")
    ap.add_argument("--acc-bias", default="5000,20000")
    ap.add_argument("--bias-tau", type=float, default=300.0)
    ap.add_argument("--per-length", type=int, default=30)
    ap.add_argument("--first-start", type=float, default=60.0)
    ap.add_argument("--last-end", type=float, default=SPLIT_S, help="0: the whole drive")
    ap.add_argument("--lengths", default="10, 20, 30")
    ap.add_argument("--configs", default="mems_0708,mems_0708_nhc")
    ap.add_argument("--tag", default="grid")
    ap.add_argument("--no-adapt-off", action="store_true", help="keep the configuration's noise adaptation")
    a = ap.parse_args(argv)
    out = os.path.join(ROOT, "results", "mems_noise_gate", a.tag)
    os.makedirs(out, exist_ok=True)
    fl = lambda s: [float(v) for v in s.split(",")]
    rows = []
    for arw, vrw, gb, ab in itertools.product(fl(a.arw), fl(a.vrw), fl(a.gyro_bias), fl(a.acc_bias)):
        imu = {"arw_deg_sqrt_h": arw, "vrw_mps_sqrt_h": vrw, "gyro_bias_deg_h": gb, "acc_bias_mgal": ab,
               "gyro_bias_tau_s": a.bias_tau, "acc_bias_tau_s": a.bias_tau}
        row = {"arw": arw, "vrw": vrw, "gyro_bias": gb, "acc_bias": ab, "runs": {}}
        for c in a.configs.split(","):
            name = f"{c}_a{arw:g}_v{vrw:g}_g{gb:g}_b{ab:g}"
            cfg = os.path.join(out, name + ".yaml")
            open(cfg, "w").write(config_text(c, imu, a.per_length, a.first_start, a.last_end, a.lengths))
            run_dir = os.path.join(out, name)
            cmd = [os.path.join(ROOT, "build", "dkf"), "ekf", "-c", cfg, "--outages", "none", "-o", run_dir]
            if not a.no_adapt_off:
                cmd += ["--set", "filter.gnss_adapt_tau_s=0"]
            wait_quiet()
            with open(run_dir + ".log", "w") as log:
                if subprocess.call(cmd + extra, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT) != 0:
                    sys.exit(f"{name}: dkf failed, see {run_dir}.log")
            j = json.load(open(os.path.join(run_dir, "summary.json")))
            g = j["gnss"]
            nis_tr, rej_tr, rtk_tr, nrej_tr = training_counts(run_dir)
            rtk = g["by_quality"].get("1", {"tried": 0, "rejected_by_gate": 0})
            row["runs"][c] = {
                "nis3_train": nis_tr, "rej_rtk_pct_train": rej_tr, "rtk_train": rtk_tr, "rej_train": nrej_tr,
                "nis3_all": g["nis_position"]["mean_over_expected"],
                "rej_rtk_pct_all": 100.0 * rtk["rejected_by_gate"] / max(rtk["tried"], 1),
                "rmse_horiz_m": j["rmse_with_gnss_m"]["horizontal"],
                "study": {f"{s['length_s']:g}": s["median_horiz_end_m"] for s in j["outage_study"]}}
        runs = row["runs"].values()
        row["passes"] = all(r["rej_rtk_pct_train"] < 1.0 and 0.7 <= r["nis3_train"] <= 1.5 for r in runs)
        meds = [v for r in runs for v in r["study"].values()]
        row["score"] = math.exp(sum(math.log(v) for v in meds) / len(meds))
        rows.append(row)
        cells = "  ".join(f"NIS/3 {r['nis3_train']:4.2f} rej {r['rej_rtk_pct_train']:5.2f} % "
                          f"[{' '.join(f'{v:6.2f}' for v in r['study'].values())}]" for r in runs)
        print(f"arw {arw:5g} vrw {vrw:4g} gb {gb:5g} ab {ab:6g}  {cells}  gmean {row['score']:6.2f} "
              f"{'PASS' if row['passes'] else ''}", flush=True)
    json.dump(rows, open(out + ".json", "w"), indent=1)
    ok = sorted((r for r in rows if r["passes"]), key=lambda r: r["score"])
    print(f"{len(ok)} of {len(rows)} settings pass the training-part conditions")
    for r in ok[:5]:
        print(f"  arw {r['arw']:g} vrw {r['vrw']:g} gyro bias {r['gyro_bias']:g} acc bias {r['acc_bias']:g}: "
              f"gmean {r['score']:.2f}")


if __name__ == "__main__":
    main()
