#!/usr/bin/python3
"""Figures of a `dkf experiment` report folder.

  /usr/bin/python3 tools/plot_experiment.py REPORT_DIR

Writes into REPORT_DIR:
  one_step_rmse.png   RMSE of the one-step-ahead position-correction prediction per 20 s window, EKF against
                      each deep-EKF variant (the paper's Figures 6 and 7)
  outage_medians.png  median horizontal error at the outage end per outage length, EKF against each variant
  training.png        training and validation loss per epoch
Needs Debian's python3-matplotlib and python3-numpy (/usr/bin/python3).
"""
import csv
import json
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# More variants than the default 10-colour cycle: use 20 distinct colours.
plt.rcParams["axes.prop_cycle"] = plt.cycler(color=plt.get_cmap("tab20").colors)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    if not os.path.exists(os.path.join(d, "summary.json")):
        sys.exit(f"plot_experiment: {d}/summary.json not found (is this a dkf experiment report?)")
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    title = summary.get("dataset", "")

    w = defaultdict(list)
    for r in rows(os.path.join(d, "one_step_windows.csv")):
        w[r["variant"]].append(r)
    if w:
        fig, ax = plt.subplots(figsize=(10, 4))
        first = next(iter(w.values()))
        ax.plot([float(r["window_start_s"]) for r in first], [float(r["rmse_ekf_m"]) for r in first], "k-o", ms=3,
                label="EKF")
        for name, rs in w.items():
            ax.plot([float(r["window_start_s"]) for r in rs], [float(r["rmse_dkf_m"]) for r in rs], "-o", ms=3,
                    label=f"deep EKF {name}")
        ax.set_xlabel("start of 20 s window (s)")
        ax.set_ylabel("RMSE of predicted position correction (m)")
        ax.set_title(f"{title}: one step ahead from posteriors (paper's protocol)", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "one_step_rmse.png"), dpi=120)
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ekf = summary["ekf"]["outage_study"]
    lens = [r["length_s"] for r in ekf]
    ax.plot(lens, [r["median_horiz_end_m"] for r in ekf], "k-o", lw=2, label="EKF (prediction only)")
    for v in summary["variants"]:
        s = v["outage_study"]
        ax.plot([r["length_s"] for r in s], [r["median_horiz_end_m"] for r in s], "-o", ms=3,
                label=f"deep EKF {v['name']}")
    ax.set_yscale("log")
    ax.set_xlabel("outage length (s)")
    ax.set_ylabel("median horizontal error at outage end (m)")
    ax.set_title(f"{title}: GNSS outages on the test part", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "outage_medians.png"), dpi=120)
    plt.close(fig)

    h = defaultdict(list)
    for r in rows(os.path.join(d, "training_history.csv")):
        h[r["variant"]].append(r)
    fig, ax = plt.subplots(figsize=(8, 4))
    for name, rs in h.items():
        line, = ax.plot([int(r["epoch"]) + 1 for r in rs], [float(r["train_loss"]) for r in rs], lw=1, label=name)
        ax.plot([int(r["epoch"]) + 1 for r in rs], [float(r["val_loss"]) for r in rs], "--", lw=1,
                color=line.get_color())
    ax.set_xlabel("epoch")
    ax.set_ylabel("loss (normalised units; dashed: validation)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "training.png"), dpi=120)
    plt.close(fig)
    print(f"plot_experiment: figures in {d}/ (one_step_rmse.png, outage_medians.png, training.png)")


if __name__ == "__main__":
    main()
