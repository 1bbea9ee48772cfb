#!/usr/bin/python3
"""The IMU noise model against the GNSS NIS and the outage study (docs/gnss-integrity.md, section 6).

Runs `dkf ekf` (defaults: gate on, outage study included unless --no-study) with copies of shipped KITTI
configurations whose `imu:` keys, white GNSS sigma (data.gnss_sigma_m, vertical twice the horizontal) and
`filter:` keys may be replaced, on the validation drives (2011_09_30_drive_0018, 2011_10_03_drive_0027) or
on all 9 KITTI drives, and prints per run the position NIS / 3, the share of fixes rejected, the RMSE with
GNSS and the outage-study medians (m). Runs one at a time; with DKF_WAIT_WHILE=FILE set it waits before each
run while FILE exists (a shared machine whose other user takes timings). Writes results/imu_noise/<tag>/ and
results/imu_noise/<tag>.json.

  tools/imu_noise_study.py TAG [--drives validation|test|all] [--configs kitti_0034_100hz,kitti_0034_10hz]
                           [--set section.key=value ...] [--gnss-sigma M] [--mems] [--no-study]
                           [-- dkf ekf options...]
  e.g. --set imu.arw_deg_sqrt_h=0.2 imu.vrw_mps_sqrt_h=0.05 data.gnss_sigma_v_mps=[0.02,0.02,0.04]
"""
import argparse
import json
import os
import re
import subprocess
import sys

from study_common import ROOT, split_dkf_args, wait_quiet

VALIDATION = ["2011_09_30_drive_0018", "2011_10_03_drive_0027"]
TEST = ["2011_09_30_drive_0016", "2011_09_30_drive_0020", "2011_09_30_drive_0027", "2011_09_30_drive_0034",
        "2011_10_03_drive_0034", "2011_10_03_drive_0042", "2011_10_03_drive_0047"]


def replace_keys(text, pairs, src):
    original = text
    for kv in pairs:
        sk, v = kv.split("=", 1)
        section, k = sk.split(".", 1)
        if v.startswith("@"):
            # The configuration's own value of another key (e.g. imu.unaided_arw_deg_sqrt_h=@arw_deg_sqrt_h).
            m = (re.search(rf"^  {v[1:]}: ([^\s#]+)", original, flags=re.M)
                 or re.search(rf"[{{,] *{v[1:]}: ([^,}}]+)", original))
            if not m:
                sys.exit(f"{v[1:]}: not found in {src}")
            v = m.group(1)
        # A key of the block style (two-space indent) or of a flow map ({k: v, ...}).
        text, n = re.subn(rf"^(  {k}:) [^#\n]*?(\s*(#.*)?)$", rf"\1 {v}\2", text, flags=re.M)
        if n == 0:
            text, n = re.subn(rf"([{{,] *{k}:) [^,}}]+", rf"\1 {v}", text)
        if n == 0:
            # Not in the file: add it to the section (block style only).
            text, n = re.subn(rf"^{section}:\s*(#.*)?\n", lambda m: m.group(0) + f"  {k}: {v}\n", text,
                              count=1, flags=re.M)
        if n == 0 and not re.search(rf"^{section}:", text, flags=re.M):
            # Nor the section (e.g. experimental:): a new one at the end.
            text = text.rstrip("\n") + f"\n{section}:\n  {k}: {v}\n"
            n = 1
        if n != 1:
            sys.exit(f"{section}.{k}: not found once in {src}")
    return text


def main():
    argv, extra = split_dkf_args()
    ap = argparse.ArgumentParser()
    ap.add_argument("tag")
    ap.add_argument("--drives", default="validation", choices=["validation", "test", "all"])
    ap.add_argument("--configs", default="kitti_0034_100hz,kitti_0034_10hz")
    ap.add_argument("--set", nargs="*", default=[])
    ap.add_argument("--gnss-sigma", type=float)
    ap.add_argument("--mems", action="store_true", help="also the MEMS drive with config/mems_0708*.yaml "
                    "(only the extra dkf options apply to it)")
    ap.add_argument("--no-study", action="store_true")
    a = ap.parse_args(argv)
    drives = {"validation": VALIDATION, "test": TEST, "all": VALIDATION + TEST}[a.drives]
    out = os.path.join(ROOT, "results", "imu_noise", a.tag)
    os.makedirs(out, exist_ok=True)
    runs = []
    for c in a.configs.split(","):
        src = os.path.join(ROOT, "config", c + ".yaml")
        t = open(src).read()
        if a.gnss_sigma is not None:
            w = a.gnss_sigma
            t, n = re.subn(r"gnss_sigma_m: \[0\.1, 0\.1, 0\.2\]", f"gnss_sigma_m: [{w}, {w}, {2 * w}]", t)
            if n != 1:
                sys.exit(f"data.gnss_sigma_m not found in {src}")
        t = replace_keys(t, a.set, src)
        cfg = os.path.join(out, f"cfg_{c}.yaml")
        open(cfg, "w").write(t)
        for d in drives:
            data = (f"data/kitti/extract_100hz/{d}_extract.csv" if "100hz" in c else f"data/kitti/raw_sync/{d}_oxts")
            runs.append((f"{d}_{c}", ["-c", cfg, "-d", data]))
    if a.mems:
        runs.append(("mems_0708", ["-c", "config/mems_0708.yaml"]))
        if any("nhc" in c for c in a.configs.split(",")):
            runs.append(("mems_0708_nhc", ["-c", "config/mems_0708_nhc.yaml"]))
    rows = {}
    for name, args in runs:
        wait_quiet()
        run_dir = os.path.join(out, name)
        cmd = [os.path.join(ROOT, "build", "dkf"), "ekf", *args, "--outages", "none", "-o", run_dir, *extra]
        if a.no_study:
            cmd.append("--no-study")
        with open(run_dir + ".log", "w") as log:
            rc = subprocess.call(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
        if rc != 0:
            sys.exit(f"{name}: dkf failed ({rc}), see {run_dir}.log")
        j = json.load(open(os.path.join(run_dir, "summary.json")))
        g = j["gnss"]
        tried = g["used"] + g["rejected_by_gate"]
        r = {"nis_pos_ratio": g["nis_position"]["mean_over_expected"],
             "nis_pos_outside_95": g["nis_position"]["share_outside_95_band"],
             "rejected_pct": 100.0 * g["rejected_by_gate"] / max(tried, 1),
             "rmse_horiz_m": j["rmse_with_gnss_m"]["horizontal"],
             "study": {f"{s['length_s']:.0f}": s["median_horiz_end_m"] for s in j.get("outage_study", [])}}
        rows[name] = r
        study = " ".join(f"{v:7.2f}" for v in r["study"].values())
        print(f"{name:40s} NIS/3 {r['nis_pos_ratio']:5.2f} out95 {r['nis_pos_outside_95']:5.3f} "
              f"rej {r['rejected_pct']:5.2f} % RMSE {r['rmse_horiz_m']:.3f} m  study {study}", flush=True)
    json.dump(rows, open(os.path.join(ROOT, "results", "imu_noise", a.tag + ".json"), "w"), indent=1)


if __name__ == "__main__":
    main()
