#!/usr/bin/python3
"""Where an IMU-only solution's KITTI t_rel comes from: its heading or its speed.

  /usr/bin/python3 tools/odometry_decompose.py SOLUTION.csv EXTRACT.csv [--dkf build/dkf] [--json OUT]

SOLUTION.csv: a dkf solution (results/<name>/solution.csv) of a KITTI drive; EXTRACT.csv: the drive's
100 Hz OXTS stream (data/kitti/extract_100hz/<drive>_extract.csv), read by dkf's own reader through the
Python module (dkf.load_dataset(EXTRACT, format="kitti_csv").reference: rows whose time does not increase
left out, attitude and velocity in FRD/NED; docs/python.md: the module must be built). Four trajectories
are scored with `dkf eval odometry --reference` against the reference interpolated to the solution's
epochs:

  estimate          the solution as it is;
  true heading      the estimate's speed along the reference's direction of travel, with the
                    reference's attitude: what is left is the speed error;
  true speed        the reference's speed along the estimate's direction of travel, with the
                    estimate's attitude: what is left is the heading (and attitude) error;
  reference, integrated
                    the reference's own velocity integrated like the two above: the floor of the
                    construction (the OXTS velocity and position are not exactly consistent).

With --gaps, two more: the estimate's own velocity integrated (to compare with the next), and the same
after the heading change across each data gap (a step between epochs longer than --gap-s) is taken from
the reference: what the gaps' heading errors cost (a gap is bridged by interpolating the rates, and
nothing observes the heading across it without GNSS).

The integrated tracks start at the reference's first position and use a flat-earth step per epoch
(WGS-84 radii at the start), which over a few km adds far less than the errors measured here.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

from dkf_module import import_dkf

A_WGS84 = 6378137.0
E2_WGS84 = 6.69437999014e-3


def fail(msg):
    print(f"odometry_decompose: {msg}", file=sys.stderr)
    sys.exit(2)


def read_csv(path, comment="#"):
    try:
        with open(path) as f:
            lines = [ln for ln in f if not ln.startswith(comment) and ln.strip()]
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    header = lines[0].strip().split(",")
    try:
        data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    except ValueError as e:
        fail(f"{path}: not a numeric CSV ({e})")
    if data.ndim != 2 or data.shape[1] != len(header):
        fail(f"{path}: rows do not match the header's {len(header)} columns")
    return header, data


def column(path, header, data, name):
    if name not in header:
        fail(f"{path}: no column '{name}'")
    return data[:, header.index(name)]


def unwrap_deg(a):
    return np.degrees(np.unwrap(np.radians(a)))


def integrate(t, v_ned, lat0_deg, lon0_deg, h0_m):
    """Positions (lat, lon deg, h m) from NED velocity, trapezoidal, flat earth at the start."""
    lat0 = math.radians(lat0_deg)
    w = math.sqrt(1.0 - E2_WGS84 * math.sin(lat0) ** 2)
    r_m = A_WGS84 * (1.0 - E2_WGS84) / w**3 + h0_m
    r_n = A_WGS84 / w + h0_m
    dt = np.diff(t)
    step = 0.5 * (v_ned[1:] + v_ned[:-1]) * dt[:, None]
    ned = np.vstack([np.zeros(3), np.cumsum(step, axis=0)])
    lat = lat0_deg + np.degrees(ned[:, 0] / r_m)
    lon = lon0_deg + np.degrees(ned[:, 1] / (r_n * math.cos(lat0)))
    return lat, lon, h0_m - ned[:, 2]


def write_solution(path, t, lat, lon, h, euler_deg):
    euler_deg = (euler_deg + 180.0) % 360.0 - 180.0  # interpolated from unwrapped angles
    with open(path, "w") as f:
        f.write("time_s,lat_deg,lon_deg,h_m,roll_deg,pitch_deg,yaw_deg\n")
        for i in range(len(t)):
            f.write(f"{t[i]:.6f},{lat[i]:.10f},{lon[i]:.10f},{h[i]:.4f},"
                    f"{euler_deg[i, 0]:.5f},{euler_deg[i, 1]:.5f},{euler_deg[i, 2]:.5f}\n")


def score(dkf, solution, reference, out_json):
    cmd = [dkf, "eval", "odometry", "--solution", solution, "--reference", reference, "--json", out_json]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} failed: {r.stderr.strip()}")
    with open(out_json) as f:
        j = json.load(f)
    return j["t_rel_pct"], j["r_rel_deg_per_100m"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("solution")
    ap.add_argument("extract")
    ap.add_argument("--dkf", default="build/dkf")
    ap.add_argument("--json")
    ap.add_argument("--gaps", action="store_true", help="also score the tracks with the gaps' headings")
    ap.add_argument("--gap-s", type=float, default=0.25, help="a longer step between epochs is a gap (s)")
    a = ap.parse_args()
    if not os.access(a.dkf, os.X_OK):
        fail(f"{a.dkf}: no dkf program there (build it, or give --dkf)")

    sh, sd = read_csv(a.solution)
    t = column(a.solution, sh, sd, "time_s")
    v_est = np.stack([column(a.solution, sh, sd, k) for k in ("vn_mps", "ve_mps", "vd_mps")], axis=1)
    e_est = np.stack([column(a.solution, sh, sd, k) for k in ("roll_deg", "pitch_deg", "yaw_deg")],
                     axis=1)

    dkf = import_dkf("odometry_decompose")
    try:
        # N x 10: t_s, lat_deg, lon_deg, h_m, v NED (m/s), roll/pitch/yaw (deg, FRD body in NED).
        ref_states = dkf.load_dataset(a.extract, format="kitti_csv").reference
    except ValueError as e:
        fail(str(e))
    tr = ref_states[:, 0]
    if t[0] < tr[0] or t[-1] > tr[-1]:
        fail(f"{a.solution}: its epochs ({t[0]:.2f}-{t[-1]:.2f} s) are outside the reference's "
             f"({tr[0]:.2f}-{tr[-1]:.2f} s); is it the same drive?")

    def ref(k):
        return np.interp(t, tr, ref_states[:, k])

    lat_r, lon_r, h_r = ref(1), ref(2), ref(3)
    v_ref = np.stack([ref(4), ref(5), ref(6)], axis=1)
    e_ref = np.stack([np.interp(t, tr, unwrap_deg(ref_states[:, 7 + k])) for k in range(3)], axis=1)

    speed_est = np.linalg.norm(v_est, axis=1)
    speed_ref = np.linalg.norm(v_ref, axis=1)
    unit = lambda v, s: v / np.maximum(s, 1e-9)[:, None]  # noqa: E731
    tracks = {
        "true heading": (speed_est[:, None] * unit(v_ref, speed_ref), e_ref),
        "true speed": (speed_ref[:, None] * unit(v_est, speed_est), e_est),
        "reference, integrated": (v_ref, e_ref),
    }
    if a.gaps:
        # The yaw error's jump across each gap, summed from the start: turned back out of the
        # estimate's velocity and yaw (a rotation about the local vertical changes only the yaw).
        yaw_err = (e_est[:, 2] - e_ref[:, 2] + 180.0) % 360.0 - 180.0
        gap = np.diff(t) > a.gap_s
        jump = np.where(gap, (np.diff(yaw_err) + 180.0) % 360.0 - 180.0, 0.0)
        c = np.radians(np.concatenate([[0.0], np.cumsum(jump)]))
        v_fix = np.stack([np.cos(c) * v_est[:, 0] + np.sin(c) * v_est[:, 1],
                          -np.sin(c) * v_est[:, 0] + np.cos(c) * v_est[:, 1], v_est[:, 2]], axis=1)
        e_fix = e_est.copy()
        e_fix[:, 2] -= np.degrees(c)
        tracks["estimate, integrated"] = (v_est, e_est)
        tracks["estimate, gap headings from the reference"] = (v_fix, e_fix)
        print(f"{int(gap.sum())} gaps; yaw error jumps (deg): "
              + ", ".join(f"{j:+.2f} at {t[i]:.1f} s" for i, j in enumerate(jump) if gap[i]))
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        ref_csv = os.path.join(tmp, "reference.csv")
        write_solution(ref_csv, t, lat_r, lon_r, h_r, e_ref)
        results["estimate"] = score(a.dkf, a.solution, ref_csv, os.path.join(tmp, "e.json"))
        for i, (name, (v, e)) in enumerate(tracks.items()):
            path = os.path.join(tmp, f"track{i}.csv")
            lat, lon, h = integrate(t, v, lat_r[0], lon_r[0], h_r[0])
            write_solution(path, t, lat, lon, h, e)
            results[name] = score(a.dkf, path, ref_csv, os.path.join(tmp, f"t{i}.json"))
    print(f"{'track':<24} {'t_rel %':>8} {'r_rel deg/100m':>15}")
    for name, (tr_pct, rr) in results.items():
        print(f"{name:<24} {tr_pct:8.3f} {rr:15.4f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({k: {"t_rel_pct": v[0], "r_rel_deg_per_100m": v[1]} for k, v in results.items()},
                      f, indent=1)


if __name__ == "__main__":
    main()
