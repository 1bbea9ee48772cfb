#!/usr/bin/python3
"""Figures of a dkf results folder (written by `dkf ekf` / `dkf run`): the script of `dkf plot`.

  dkf plot RESULTS_DIR [--out DIR]
  /usr/bin/python3 src/cli/plot_results.py RESULTS_DIR [--out DIR]    (what dkf plot runs)

Writes into RESULTS_DIR (or --out), each figure from the files it needs (docs/formats.md); a figure
whose file is missing is skipped with a note:
  trajectory.png        the track (east/north, m) with the reference track (errors.csv) and the
                        GNSS outages marked, as the paper's Figure 5            (solution.csv)
  position_error.png    horizontal and vertical error against the reference     (errors.csv)
  error_sigma.png       north and east error with the filter's +-3 sigma        (errors.csv, solution.csv)
  attitude.png          roll, pitch, yaw                                        (solution.csv)
  biases.png            accelerometer and gyro bias estimates with +-3 sigma    (biases.csv)
  nis.png               the GNSS updates' NIS against the gate                  (gnss_innovations.csv)
  outage_errors.png     horizontal error inside each studied outage             (outage_curves.csv)
Columns are read by name (a new column is ignored). Needs matplotlib and NumPy: Debian's
python3-matplotlib, so /usr/bin/python3, not a virtual environment's python3.
"""
import argparse
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:
    sys.exit(f"plot_results: {e.name or e} is not installed for {sys.executable} "
             "(Debian: apt install python3-matplotlib; or run with a Python that has matplotlib: dkf plot --python)")

# The epoch time's column: time_s in every results file, t_s in older gnss_innovations.csv files.
TIME_COLUMNS = ("time_s", "t_s")


def read_table(path):
    """The columns of a CSV file with a header line, by name (numbers as float arrays, the rest as
    string arrays); None if the file does not exist."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.reader(line for line in f if line.strip() and not line.startswith("#")))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    table = {}
    for i, name in enumerate(header):
        values = [r[i] if i < len(r) else "nan" for r in body]
        try:
            table[name.strip()] = np.array(values, dtype=float)
        except ValueError:
            table[name.strip()] = np.array(values)
    return table


def column(table, path, *names):
    """The first of the named columns the table has; an error naming the file otherwise."""
    for n in names:
        if n in table:
            return table[n]
    sys.exit(f"plot_results: {path} has none of the columns {', '.join(names)} (it has {', '.join(table)})")


def rows(table):
    return len(next(iter(table.values()))) if table else 0


def outage_windows(summary):
    return [(o["start_s"], o["start_s"] + o["length_s"]) for o in summary.get("outages", [])]


def shade(axis, windows):
    for s, e in windows:
        axis.axvspan(s, e, color="tab:red", alpha=0.15)


def save(fig, out, name, written, dpi=130):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=dpi)
    plt.close(fig)
    written.append(name)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = a.out or a.results
    path = lambda name: os.path.join(a.results, name)  # noqa: E731
    sol = read_table(path("solution.csv"))
    if not sol:
        sys.exit(f"plot_results: {path('solution.csv')} not found or empty (is {a.results} a dkf results folder?)")
    os.makedirs(out, exist_ok=True)
    summary = {}
    if os.path.exists(path("summary.json")):
        with open(path("summary.json")) as f:
            summary = json.load(f)
    windows = outage_windows(summary)
    title = f"{summary.get('filter', 'filter')} on {summary.get('dataset', os.path.basename(os.path.abspath(a.results)))}"
    written, notes = [], []

    t = column(sol, path("solution.csv"), *TIME_COLUMNS)
    err = read_table(path("errors.csv"))
    if err is not None and rows(err) == 0:
        err = None
    if err is None:
        notes.append("no errors.csv (a run without a reference): no reference track, "
                     "position_error.png and error_sigma.png skipped")
    else:
        te = column(err, path("errors.csv"), *TIME_COLUMNS)

    # Track in a local east/north frame (a spherical approximation is enough for a picture).
    lat0, lon0 = math.radians(sol["lat_deg"][0]), math.radians(sol["lon_deg"][0])
    r = 6378137.0
    north = (np.radians(sol["lat_deg"]) - lat0) * r
    east = (np.radians(sol["lon_deg"]) - lon0) * r * math.cos(lat0)
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.plot(east, north, color="0.3", lw=1.2, label="filter solution")
    if err is not None:
        # errors.csv is estimate minus reference at a subset of the solution's epochs.
        ref_n = np.interp(te, t, north) - err["err_n_m"]
        ref_e = np.interp(te, t, east) - err["err_e_m"]
        ax.plot(ref_e, ref_n, color="tab:blue", lw=0.9, ls="--", label="reference")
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
    save(fig, out, "trajectory.png", written)

    if err is not None:
        fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
        ax[0].plot(te, err["err_horiz_m"], lw=0.8)
        ax[0].set_ylabel("horizontal error (m)")
        ax[0].set_yscale("log")
        ax[1].plot(te, err["err_d_m"], lw=0.8, color="tab:orange")
        ax[1].set_ylabel("down error (m)")
        ax[1].set_xlabel("time (s)")
        for axis in ax:
            shade(axis, windows)
            axis.grid(alpha=0.3)
        ax[0].set_title(title + " — error against the reference (outages shaded)", fontsize=9)
        save(fig, out, "position_error.png", written)

        # The filter's own claim: the error should stay inside +-3 sigma (about 99.7 % of the epochs).
        fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
        for axis, comp, label in ((ax[0], "n", "north"), (ax[1], "e", "east")):
            e = err[f"err_{comp}_m"]
            s3 = 3.0 * np.interp(te, t, column(sol, path("solution.csv"), f"sigma_{comp}_m"))
            inside = np.mean(np.abs(e) <= s3) * 100.0 if len(e) else float("nan")
            axis.fill_between(te, -s3, s3, color="tab:blue", alpha=0.2, lw=0, label="±3σ (filter)")
            axis.plot(te, e, lw=0.8, color="k", label=f"{label} error ({inside:.1f} % inside ±3σ)")
            axis.set_ylabel(f"{label} error (m)")
            shade(axis, windows)
            axis.grid(alpha=0.3)
            axis.legend(loc="upper left", fontsize=8)
        ax[1].set_xlabel("time (s)")
        ax[0].set_title(title + " — horizontal error and its ±3σ envelope", fontsize=9)
        save(fig, out, "error_sigma.png", written)

    fig, ax = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    for axis, name in zip(ax, ("roll", "pitch", "yaw")):
        axis.plot(t, sol[f"{name}_deg"], lw=0.8)
        axis.set_ylabel(f"{name} (deg)")
        shade(axis, windows)
        axis.grid(alpha=0.3)
    ax[2].set_xlabel("time (s)")
    ax[0].set_title(title + " — attitude (body FRD to NED)", fontsize=9)
    save(fig, out, "attitude.png", written)

    bias = read_table(path("biases.csv"))
    if not bias:
        notes.append("no biases.csv: biases.png skipped")
    else:
        tb = column(bias, path("biases.csv"), *TIME_COLUMNS)
        fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
        for axis, kind, unit in ((ax[0], "a", "mps2"), (ax[1], "g", "degph")):
            for k, colour in zip("xyz", ("tab:blue", "tab:orange", "tab:green")):
                b = bias[f"b{kind}{k}_{unit}"]
                s3 = 3.0 * bias[f"sigma_b{kind}{k}_{unit}"]
                axis.plot(tb, b, lw=0.9, color=colour, label=k)
                axis.fill_between(tb, b - s3, b + s3, color=colour, alpha=0.12, lw=0)
            axis.grid(alpha=0.3)
            axis.legend(loc="upper right", fontsize=8, ncol=3)
        ax[0].set_ylabel("accelerometer bias (m/s²)")
        ax[1].set_ylabel("gyro bias (°/h)")
        ax[1].set_xlabel("time (s)")
        ax[0].set_title(title + " — bias estimates, body FRD, shaded ±3σ", fontsize=9)
        save(fig, out, "biases.png", written)

    inn = read_table(path("gnss_innovations.csv"))
    if not inn:
        notes.append("no GNSS updates in gnss_innovations.csv (or no such file): nis.png skipped")
    else:
        ti = column(inn, path("gnss_innovations.csv"), *TIME_COLUMNS)
        kinds = [k for k in ("position", "velocity") if np.any(inn["kind"] == k)]
        fig, ax = plt.subplots(len(kinds), 1, figsize=(10, 3.2 * len(kinds)), sharex=True, squeeze=False)
        for axis, kind in zip(ax[:, 0], kinds):
            m = inn["kind"] == kind
            for result, colour in (("used", "tab:blue"), ("reacquired", "tab:green"),
                                   ("downweighted", "tab:orange"), ("rejected", "tab:red")):
                k = m & (inn["result"] == result)
                if np.any(k):
                    axis.plot(ti[k], np.maximum(inn["nis"][k], 1e-4), ".", ms=2.5, color=colour,
                              label=f"{result} ({np.count_nonzero(k)})")
            gate = inn["gate_chi2"][m]
            if np.any(gate > 0):
                axis.axhline(np.max(gate), color="tab:red", ls="--", lw=0.8, label="gate")
            # The 95 % band of a chi-square with 3 degrees of freedom: where a consistent filter's NIS lies.
            for y in (0.216, 9.348):
                axis.axhline(y, color="0.4", ls=":", lw=0.8)
            axis.set_yscale("log")
            axis.set_ylabel(f"{kind} NIS")
            shade(axis, windows)
            axis.grid(alpha=0.3)
            axis.legend(loc="upper right", fontsize=8, ncol=3)
        ax[-1, 0].set_xlabel("time (s)")
        ax[0, 0].set_title(title + " — GNSS NIS (dotted: χ²(3) 95 % band)", fontsize=9)
        save(fig, out, "nis.png", written)

    curves = read_table(path("outage_curves.csv"))
    if not curves:
        notes.append("no outage_curves.csv (no outage study): outage_errors.png skipped")
    else:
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
        save(fig, out, "outage_errors.png", written, dpi=120)
    for n in notes:
        print(f"plot_results: note: {n}")
    print(f"plot_results: figures in {out}/ ({', '.join(written)})")


if __name__ == "__main__":
    main()
