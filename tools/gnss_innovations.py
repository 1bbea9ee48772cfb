#!/usr/bin/env python3
"""Where a filter's GNSS innovations stop being white (docs/gnss-integrity.md). Reads the results folders
of `dkf ekf` runs (gnss_innovations.csv and solution.csv) and prints, per run, for the position
innovations: the NIS mean over 3, the lag-1 (one fix) and lag-10 autocorrelation of each horizontal axis
(white: 0), the time offset that best explains the innovation by the velocity (innov ~ -v * dt: a clock
or latency error between GNSS and IMU), and the NIS mean over 3 with the innovations' own sample
covariance in place of the filter's S (how far a constant R scale could go).

Usage: tools/gnss_innovations.py RESULTS_DIR [RESULTS_DIR ...]
"""
import csv
import sys

import numpy as np


def load(run):
    rows = list(csv.DictReader(open(f"{run}/gnss_innovations.csv")))
    pos = [r for r in rows if r["kind"] == "position"]
    t = np.array([float(r["time_s"]) for r in pos])
    y = np.array([[float(r[k]) for k in ("innov_n", "innov_e", "innov_d")] for r in pos])
    s = np.array([[float(r[k]) for k in ("sigma_n", "sigma_e", "sigma_d")] for r in pos])
    nis = np.array([float(r["nis"]) for r in pos])
    sol = np.genfromtxt(f"{run}/solution.csv", delimiter=",", names=True)
    vn = np.interp(t, sol["time_s"], sol["vn_mps"])
    ve = np.interp(t, sol["time_s"], sol["ve_mps"])
    return t, y, s, nis, np.stack([vn, ve], axis=1)


def autocorr(x, lag):
    x = x - x.mean()
    return float(np.dot(x[:-lag], x[lag:]) / np.dot(x, x)) if len(x) > lag else float("nan")


def main():
    print(f"{'run':40s} {'NIS/3':>6s} {'ac1_n':>6s} {'ac1_e':>6s} {'ac10_n':>6s} {'ac10_e':>6s} {'lag_ms':>7s} {'S-scale':>7s}")
    for run in sys.argv[1:]:
        t, y, s, nis, v = load(run)
        # Consecutive fixes only (no outage or gap between them) for the autocorrelations.
        ac = [autocorr(y[:, i], 1) for i in (0, 1)] + [autocorr(y[:, i], 10) for i in (0, 1)]
        # Least squares for innov_h = -v_h * dt (both horizontal axes together).
        vv = v.reshape(-1)
        yy = y[:, :2].reshape(-1)
        dt = -float(np.dot(vv, yy) / np.dot(vv, vv))
        # The variance ratio E[y^2] / E[S] per axis, averaged: the R scale that would make NIS/3 = 1.
        scale = float(np.mean(np.mean(y ** 2, axis=0) / np.mean(s ** 2, axis=0)))
        print(f"{run[-40:]:40s} {nis.mean() / 3:6.2f} {ac[0]:6.2f} {ac[1]:6.2f} {ac[2]:6.2f} {ac[3]:6.2f} {1e3 * dt:7.1f} {scale:7.2f}")


if __name__ == "__main__":
    main()
