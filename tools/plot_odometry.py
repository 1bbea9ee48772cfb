#!/usr/bin/python3
"""Per-drive KITTI relative translational error (t_rel) beside AI-IMU's published figures.

  /usr/bin/python3 tools/plot_odometry.py RESULTS.json [--published tools/ai_imu_kitti.json] [--out odometry.png]

RESULTS.json holds dkf's per-drive results, keyed by the KITTI raw drive name:
  {"2011_10_03_drive_0027": {"t_rel_pct": 1.01, "r_rel_deg_per_100m": 0.30, "label": "EKF"}, ...}
(t_rel_pct and r_rel_deg_per_100m as `dkf eval odometry --json` writes them; label optional). A file
written by `dkf eval odometry --json` for one drive is accepted too, under its "reference" name.
The published figures (tools/ai_imu_kitti.json, with their citation) map KITTI odometry sequences to
raw drives; a null figure is drawn as "n/a". Needs Debian's python3-matplotlib.
"""
import argparse
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fail(msg):
    print(f"plot_odometry: {msg}", file=sys.stderr)
    sys.exit(2)


def drive_key(name):
    """'2011_10_03_drive_0034_oxts (KITTI OXTS 10 Hz sync)' -> '2011_10_03_drive_0034'."""
    m = re.search(r"\d{4}_\d{2}_\d{2}_drive_\d{4}", name)
    return m.group(0) if m else name


def load_results(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{path}: {e}")
    if "t_rel_pct" in data and "reference" in data:  # one `dkf eval odometry --json` file
        data = {drive_key(data["reference"]): data}
    out = {}
    for drive, r in data.items():
        if not isinstance(r, dict) or "t_rel_pct" not in r:
            fail(f"{path}: entry '{drive}' has no t_rel_pct")
        out[drive_key(drive)] = r
    if not out:
        fail(f"{path}: no drives")
    return out


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("--published", default=os.path.join(here, "ai_imu_kitti.json"))
    ap.add_argument("--out", default=None, help="PNG (default: odometry.png beside RESULTS.json)")
    a = ap.parse_args()
    ours = load_results(a.results)
    with open(a.published) as f:
        pub = json.load(f)
    seq_of_drive = {v["drive"]: (k, v.get("t_rel_pct")) for k, v in pub["sequences"].items()}

    drives = sorted(ours, key=lambda d: (seq_of_drive.get(d, ("zz", None))[0], d))
    labels, dkf_t, ai_t = [], [], []
    for d in drives:
        seq = seq_of_drive.get(d, (None, None))
        labels.append(f"{seq[0]}\n{d[:10]}\n{d[-10:]}" if seq[0] else d)
        v = ours[d].get("t_rel_pct")
        dkf_t.append(float("nan") if v is None else float(v))
        ai_t.append(float("nan") if seq[1] is None else float(seq[1]))

    fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(drives) + 2), 4.5))
    x = range(len(drives))
    w = 0.38
    name = next((r["label"] for r in ours.values() if "label" in r), "dkf")
    ax.bar([i - w / 2 for i in x], [0 if math.isnan(v) else v for v in dkf_t], w, label=name, color="tab:blue")
    ax.bar([i + w / 2 for i in x], [0 if math.isnan(v) else v for v in ai_t], w,
           label="AI-IMU (Brossard et al. 2020, published)", color="tab:orange")
    top = max([v for v in dkf_t + ai_t if not math.isnan(v)] + [pub.get("average_t_rel_pct") or 0.0, 1.0])
    for i in x:
        for off, v in ((-w / 2, dkf_t[i]), (w / 2, ai_t[i])):
            ax.text(i + off, (0 if math.isnan(v) else v) + 0.01 * top, "n/a" if math.isnan(v) else f"{v:.2f}",
                    ha="center", va="bottom", fontsize=8)
    if pub.get("average_t_rel_pct") is not None:
        ax.axhline(pub["average_t_rel_pct"], color="tab:orange", ls="--", lw=1,
                   label=f"AI-IMU average over its sequences ({pub['average_t_rel_pct']:.2f} %)")
    ax.set_xticks(list(x))
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_ylabel("t_rel (%), KITTI devkit, 100-800 m")
    ax.set_title("Relative translational error per KITTI drive")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_ylim(0, 1.2 * top)
    fig.tight_layout()
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.results)), "odometry.png")
    fig.savefig(out, dpi=120)
    print(f"plot_odometry: wrote {out}")


if __name__ == "__main__":
    main()
