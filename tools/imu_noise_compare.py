#!/usr/bin/python3
"""Compares two runs of tools/imu_noise_study.py (docs/gnss-integrity.md, section 6) as markdown tables.

  tools/imu_noise_compare.py OLD_TAG NEW_TAG [OLD_GATEOFF_TAG NEW_GATEOFF_TAG]

Per run: position NIS / 3 (inside 0.7-1.5 in bold), genuine fixes rejected, RMSE with GNSS, and the outage-study
medians (m) with their ratio new / old. With the gate-off tags also the ratio defaults / gate off of every
outage length (the issue's "within 5 % of the gate-off figures"), old and new. Validation drives are marked.
"""
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VALIDATION = ("2011_09_30_drive_0018", "2011_10_03_drive_0027")


def load(tag):
    return json.load(open(os.path.join(ROOT, "results", "imu_noise", tag + ".json")))


def nis(x):
    return f"**{x:.2f}**" if 0.7 <= x <= 1.5 else f"{x:.2f}"


def label(name):
    for v in VALIDATION:
        if name.startswith(v):
            return name.replace("_kitti_0034_", ", ") + " (validation)"
    return name.replace("_kitti_0034_", ", ")


def main():
    old, new = load(sys.argv[1]), load(sys.argv[2])
    offs = (load(sys.argv[3]), load(sys.argv[4])) if len(sys.argv) > 4 else None
    print("| run | NIS / 3 old → new | rejected % old → new | RMSE (m) old → new | study medians (m) old → new (ratio) |")
    print("|---|---|---|---|---|")
    inside = [0, 0]
    kitti = 0
    for name in old:
        a, b = old[name], new[name]
        if "kitti" in name and "nhc" not in name:
            kitti += 1
            inside[0] += 0.7 <= a["nis_pos_ratio"] <= 1.5
            inside[1] += 0.7 <= b["nis_pos_ratio"] <= 1.5
        study = ", ".join(f"{L} s: {a['study'][L]:.2f} → {b['study'][L]:.2f} ({b['study'][L] / a['study'][L]:.2f})"
                          for L in a["study"])
        print(f"| {label(name)} | {nis(a['nis_pos_ratio'])} → {nis(b['nis_pos_ratio'])} | "
              f"{a['rejected_pct']:.2f} → {b['rejected_pct']:.2f} | {a['rmse_horiz_m']:.3f} → {b['rmse_horiz_m']:.3f} | "
              f"{study} |")
    print(f"\nKITTI runs without the NHC with NIS / 3 inside 0.7-1.5: old {inside[0]} of {kitti}, new {inside[1]} of {kitti}")
    if offs:
        print("\n| run | defaults / gate off, old | defaults / gate off, new |")
        print("|---|---|---|")
        missed = [0, 0]
        cells = 0
        for name in old:
            r = []
            for i, (d, o) in enumerate(((old, offs[0]), (new, offs[1]))):
                ratios = {L: d[name]["study"][L] / o[name]["study"][L] for L in d[name]["study"]}
                missed[i] += sum(v > 1.05 for v in ratios.values())
                r.append(", ".join(f"{L} s: **{v:.2f}**" if v > 1.05 else f"{L} s: {v:.2f}" for L, v in ratios.items()))
            cells += len(old[name]["study"])
            print(f"| {label(name)} | {r[0]} | {r[1]} |")
        print(f"\ncells more than 5 % above the gate-off median: old {missed[0]} of {cells}, new {missed[1]} of {cells}")


if __name__ == "__main__":
    main()
