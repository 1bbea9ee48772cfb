#!/usr/bin/python3
"""GNSS velocity noise adapted in both directions, position noise as given or widened only
(docs/gnss-integrity.md, section 7): runs tools/imu_noise_study.py on the validation drives for a grid of
experimental.gnss_adapt_velocity_tau_s, experimental.gnss_adapt_velocity_min_fraction, the position adapter
(off, or widening-only with tau 10 / 30 / 100 s: w10, w30, w100) and the position floor data.gnss_sigma_m
(vertical twice the horizontal), and prints one row
per setting: NIS / 3 and velocity NIS / 3 per run, the largest share of genuine fixes rejected, the RMSE
with GNSS and the outage-study medians against the shipped settings (tag SHIP: geometric mean, largest).
Existing results/imu_noise/<tag>.json are reused (delete them to rerun).

  tools/gnss_vel_adapt_grid.py [--configs kitti_0034_100hz,kitti_0034_10hz] [--vel-tau 30,100,300]
                               [--vel-frac 0.1,0.2,0.3] [--pos off,w10,w30] [--floor 0.1,0.07]
  ("pass": every NIS / 3 without the NHC within 0.75-1.4 and every run's rejections under 0.5 %, the rule
  of sections 6 and 7.) With DKF_WAIT_WHILE=FILE the study waits while FILE exists.
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def tag_of(vt, vf, pos, floor, suffix):
    return f"VA_t{vt}_f{vf}_{pos}_p{floor}{suffix}"


def study(tag, sets, configs):
    path = os.path.join(ROOT, "results", "imu_noise", tag + ".json")
    if not os.path.exists(path):
        cmd = [sys.executable, os.path.join(ROOT, "tools", "imu_noise_study.py"), tag, "--configs", configs,
               "--set", *sets]
        print("+", " ".join(cmd), flush=True)
        subprocess.check_call(cmd, cwd=ROOT, stdout=subprocess.DEVNULL)
    rows = json.load(open(path))
    for name, r in rows.items():
        s = json.load(open(os.path.join(ROOT, "results", "imu_noise", tag, name, "summary.json")))
        r["nis_vel_ratio"] = s["gnss"].get("nis_velocity", {}).get("mean_over_expected", float("nan"))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--configs", default="kitti_0034_100hz,kitti_0034_10hz")
    ap.add_argument("--vel-tau", default="30,100,300")
    ap.add_argument("--vel-frac", default="0.1,0.2,0.3")
    ap.add_argument("--pos", default="off,w10,w30")
    ap.add_argument("--floor", default="0.1")
    a = ap.parse_args()
    suffix = "" if a.configs == "kitti_0034_100hz,kitti_0034_10hz" else "_" + str(len(a.configs.split(",")))
    base = study("SHIP" + suffix, ["data.gnss_sigma_m=[0.1,0.1,0.2]"], a.configs)
    table = [("shipped", base)]
    for floor in a.floor.split(","):
        for pos in a.pos.split(","):
            for vt in a.vel_tau.split(","):
                for vf in a.vel_frac.split(","):
                    sets = [f"data.gnss_sigma_m=[{floor},{floor},{2 * float(floor):g}]",
                            f"experimental.gnss_adapt_velocity_tau_s={vt}",
                            f"experimental.gnss_adapt_velocity_min_fraction={vf}"]
                    if pos != "off":
                        sets += [f"filter.gnss_adapt_tau_s={pos[1:]}", "experimental.gnss_adapt_min_fraction=1"]
                    name = f"v tau {vt}, frac {vf}, pos {pos}, floor {floor}"
                    table.append((name, study(tag_of(vt, vf, pos, floor, suffix), sets, a.configs)))
    runs = list(base)
    print("\n| setting | NIS / 3 (" + ", ".join(runs) + ") | velocity NIS / 3 | rejected, max (%) | RMSE with GNSS (m) | "
          "study / shipped: geo. mean, max | pass |")
    print("|---|---|---|---|---|---|---|")
    for name, rows in table:
        nis = [rows[r]["nis_pos_ratio"] for r in runs if "nhc" not in r] or [rows[r]["nis_pos_ratio"] for r in runs]
        ratios = [rows[r]["study"][L] / base[r]["study"][L] for r in runs for L in base[r]["study"]]
        gm = math.exp(sum(math.log(x) for x in ratios) / len(ratios))
        rej = max(rows[r]["rejected_pct"] for r in runs)
        ok = all(0.75 <= x <= 1.4 for x in nis) and rej < 0.5
        rmse = [rows[r]["rmse_horiz_m"] for r in runs]
        print(f"| {name} | " + ", ".join(f"{rows[r]['nis_pos_ratio']:.2f}" for r in runs) + " | "
              + ", ".join(f"{rows[r]['nis_vel_ratio']:.2f}" for r in runs) + f" | {rej:.2f} | "
              + ", ".join(f"{x:.3f}" for x in rmse) + f" (mean {sum(rmse) / len(rmse):.3f}) | {gm:.2f}, {max(ratios):.2f} | "
              + ("yes" if ok else "") + " |")


if __name__ == "__main__":
    main()
