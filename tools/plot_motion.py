#!/usr/bin/python3
"""Plots a run's motion pseudo-measurements (motion.csv, docs/formats.md): the learned sigmas of the
lateral / vertical constraint over time, and the learned forward speed with its sigma against the INS's
and the reference's.

Usage: tools/plot_motion.py RESULTS_DIR [--out FILE.png]
"""
import argparse
import csv
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, name):
    out = []
    for r in rows:
        try:
            out.append(float(r[name]))
        except (KeyError, ValueError):
            out.append(math.nan)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--out")
    a = ap.parse_args()
    path = Path(a.results) / "motion.csv"
    if not path.exists():
        sys.exit(f"plot_motion.py: {path} not found (a run with a motion source writes it)")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_motion.py: {path} has no rows")
    t = column(rows, "time_s")
    fig, ax = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    ax[0].semilogy(t, column(rows, "sigma_lat_mps"), label="sigma lateral")
    ax[0].semilogy(t, column(rows, "sigma_up_mps"), label="sigma vertical")
    ax[0].set_ylabel("m/s")
    ax[0].legend()
    ax[0].set_title(f"Motion pseudo-measurements: {a.results}")
    speed = column(rows, "speed_mps")
    if any(not math.isnan(v) for v in speed):
        sig = column(rows, "sigma_speed_mps")
        lo = [s - k for s, k in zip(speed, sig)]
        hi = [s + k for s, k in zip(speed, sig)]
        ax[1].fill_between(t, lo, hi, alpha=0.3, label="learned speed +- sigma")
        ax[1].plot(t, speed, lw=0.8, label="learned speed")
    ax[1].plot(t, column(rows, "ins_speed_mps"), lw=0.8, label="INS")
    ax[1].plot(t, column(rows, "ref_speed_mps"), lw=0.8, label="reference")
    ax[1].set_ylabel("forward speed, m/s")
    ax[1].set_xlabel("t, s")
    ax[1].legend()
    out = a.out or str(Path(a.results) / "motion.png")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
