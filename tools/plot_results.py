#!/usr/bin/python3
"""Figures of a dkf results folder (written by `dkf ekf` / `dkf dkf`).

  /usr/bin/python3 tools/plot_results.py RESULTS_DIR [--out DIR]

Writes into RESULTS_DIR (or --out):
  trajectory.png      the track (east/north, m) with GNSS outages marked, as the paper's Figure 5
  position_error.png  horizontal and vertical error against the reference over time, outages shaded
  outage_errors.png   horizontal error against time inside each studied outage (if outage_curves.csv exists)
Needs Debian's python3-matplotlib and python3-numpy (call /usr/bin/python3, not a virtualenv's python3).
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    if not os.path.exists(path):
        return None
    return np.genfromtxt(path, delimiter=",", names=True, comments="#")


def outage_windows(summary):
    return [(o["start_s"], o["start_s"] + o["length_s"]) for o in summary.get("outages", [])]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = a.out or a.results
    os.makedirs(out, exist_ok=True)
    sol = read_csv(os.path.join(a.results, "solution.csv"))
    if sol is None:
        sys.exit(f"plot_results: {a.results}/solution.csv not found (is this a dkf results folder?)")
    err = read_csv(os.path.join(a.results, "errors.csv"))
    with open(os.path.join(a.results, "summary.json")) as f:
        summary = json.load(f)
    windows = outage_windows(summary)
    title = f"{summary.get('filter', 'filter')} on {summary.get('dataset', '')}"

    # Track in a local east/north frame (spherical approximation is enough for a picture).
    lat0, lon0 = math.radians(sol["lat_deg"][0]), math.radians(sol["lon_deg"][0])
    r = 6378137.0
    north = (np.radians(sol["lat_deg"]) - lat0) * r
    east = (np.radians(sol["lon_deg"]) - lon0) * r * math.cos(lat0)
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.plot(east, north, color="0.3", lw=1.2, label="filter solution")
    t = sol["time_s"]
    for i, (s, e) in enumerate(windows):
        m = (t >= s) & (t <= e)
        ax.plot(east[m], north[m], color="tab:red", lw=2.5, label="GNSS outage" if i == 0 else None)
    ax.plot(east[0], north[0], "o", color="tab:green", label="start")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "trajectory.png"), dpi=130)
    plt.close(fig)

    if err is not None and err.size:
        fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
        ax[0].plot(err["time_s"], err["err_horiz_m"], lw=0.8)
        ax[0].set_ylabel("horizontal error (m)")
        ax[0].set_yscale("log")
        ax[1].plot(err["time_s"], err["err_d_m"], lw=0.8, color="tab:orange")
        ax[1].set_ylabel("down error (m)")
        ax[1].set_xlabel("time since start (s)")
        for axis in ax:
            for s, e in windows:
                axis.axvspan(s, e, color="tab:red", alpha=0.15)
            axis.grid(alpha=0.3)
        ax[0].set_title(title + " — error against the reference (outages shaded)", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "position_error.png"), dpi=130)
        plt.close(fig)

    curves = read_csv(os.path.join(a.results, "outage_curves.csv"))
    if curves is not None and curves.size:
        lengths = sorted(set(curves["length_s"]))
        fig, axes = plt.subplots(1, len(lengths), figsize=(4 * len(lengths), 3.6), squeeze=False)
        for ax, L in zip(axes[0], lengths):
            m = curves["length_s"] == L
            for s in sorted(set(curves["start_s"][m])):
                k = m & (curves["start_s"] == s)
                ax.plot(curves["t_since_start_s"][k], curves["err_horiz_m"][k], lw=0.8, alpha=0.7)
            ax.set_title(f"{L:.0f} s outages", fontsize=9)
            ax.set_xlabel("time into outage (s)")
            ax.set_yscale("log")
            ax.grid(alpha=0.3)
        axes[0][0].set_ylabel("horizontal error (m)")
        fig.suptitle(title, fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "outage_errors.png"), dpi=120)
        plt.close(fig)
    print(f"plot_results: figures in {out}/ (trajectory.png, position_error.png, outage_errors.png)")


if __name__ == "__main__":
    main()
