#!/usr/bin/python3
"""Per-drive IMU-only t_rel of the leave-one-drive-out study (scripts/motion_loo.sh), as grouped bars.

  /usr/bin/python3 tools/plot_motion_loo.py LOO.json [--rate 100hz] [--out motion_loo_t_rel.png]

LOO.json: what tools/motion_loo_merge.py writes (docs/results/motion_loo.json). One group of bars per test
drive: the fixed constraint (IMU axes and vehicle frame, sigma from the validation grid; vehicle frame tuned
through the filter) and the learned sigmas (as trained; tuned through the filter). AI-IMU's published mean
(1.10 %, on the odometry sequences' frame ranges, not these whole drives) is drawn as a line for scale.
Needs Debian's python3-matplotlib.
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RUNS = [("imu_fixed_nhc", "fixed NHC, IMU axes"), ("imu_fixed_nhc_vframe", "fixed NHC, vehicle frame"),
        ("imu_fixed_tuned", "fixed NHC, tuned"), ("imu_learned_nhc", "learned, as trained"),
        ("imu_motion_tuned", "learned, tuned")]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("loo")
    ap.add_argument("--rate", default="100hz")
    ap.add_argument("--out", default="motion_loo_t_rel.png")
    a = ap.parse_args()
    try:
        folds = json.load(open(a.loo))["folds"][a.rate]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"plot_motion_loo: {a.loo}: no folds for {a.rate} ({e})")
    drives = [f["drive"].replace("_drive_", "\n") for f in folds]
    fig, ax = plt.subplots(figsize=(11, 4.2))
    w = 0.8 / len(RUNS)
    for k, (key, label) in enumerate(RUNS):
        vals = [f.get(key, {}).get("t_rel_pct") or float("nan") for f in folds]
        ax.bar([i + (k - (len(RUNS) - 1) / 2) * w for i in range(len(folds))], vals, w, label=label)
    ax.axhline(1.10, color="k", ls="--", lw=1, label="AI-IMU published mean (other segments)")
    ax.set_xticks(range(len(folds)))
    ax.set_xticklabels(drives, fontsize=8)
    ax.set_ylabel("IMU-only t_rel (%)")
    ax.set_title(f"Leave-one-drive-out, KITTI {a.rate.replace('hz', ' Hz')}: each drive tested by a model that never saw it")
    ax.legend(fontsize=8, ncol=3)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"plot_motion_loo: wrote {a.out}")


if __name__ == "__main__":
    main()
