#!/usr/bin/python3
"""Do the raw IMU's features carry this car's forward speed? (docs/results/online_adaptation.md)

Offline probe of the features motion/speed_features.hpp computes (per axis the RMS of the first difference
over an exponential window, and the vertical specific force's and pitch rate's RMS about a 0.5 s mean), on
KITTI 100 Hz extract drives: least squares of the reference speed on them over the first 60 % of the drive,
scored on the last 40 % (the extrapolation an outage asks for), for the features as they are and as logs;
and the centripetal speed a_lateral / omega_z in turns (|omega_z| > 0.1 rad/s) against the reference.

  tools/speed_features_probe.py DRIVE [DRIVE ...]   (e.g. 2011_10_03_drive_0047)
"""
import sys

import numpy as np

from study_common import ROOT


def load(drive):
    lines = [l for l in open(f"{ROOT}/data/kitti/extract_100hz/{drive}_extract.csv") if not l.startswith("#")]
    names = lines[0].strip().split(",")
    a = np.loadtxt(lines[1:], delimiter=",")
    return {n: a[:, i] for i, n in enumerate(names)}


def features(d, tau_s=0.5, dt_s=0.01):
    x = np.stack([d["ax"], d["ay"], d["az"], d["wx"], d["wy"], d["wz"]], 1)
    dx = np.diff(x, axis=0, prepend=x[:1])
    a, a_mean = dt_s / tau_s, dt_s / 0.5
    p, mean, band, out = np.zeros(6), x[0, [2, 4]].copy(), np.zeros(2), []
    for i in range(len(x)):
        p += a * (dx[i] ** 2 - p)
        b = x[i, [2, 4]]
        mean += a_mean * (b - mean)
        band += a * ((b - mean) ** 2 - band)
        out.append(np.concatenate([[1.0], np.sqrt(p), np.sqrt(band)]))
    return np.array(out)


def rms(e):
    return float(np.sqrt(np.mean(e ** 2)))


def main():
    for drive in sys.argv[1:]:
        d = load(drive)
        v = np.hypot(d["ve"], d["vn"])
        F = features(d)[::10]
        vs = v[::10]
        n, k, s = len(vs), int(0.6 * len(vs)), 20
        line = f"{drive}: speed std (last 40 %) {vs[k:].std():.2f} m/s"
        for name, G in [("rms", F), ("log", np.column_stack([F[:, 0], np.log(F[:, 1:] + 1e-9)]))]:
            th, *_ = np.linalg.lstsq(G[s:k], vs[s:k], rcond=None)
            line += f"; {name}: fit {rms(G[s:k] @ th - vs[s:k]):.2f}, extrapolated {rms(G[k:] @ th - vs[k:]):.2f}"
        # KITTI's axes are forward-left-up: turning left (omega_z > 0) the centripetal force points left (+y).
        turn = np.abs(d["wz"]) > 0.1
        vc = d["ay"][turn] / d["wz"][turn]
        line += (f"; centripetal in turns ({turn.mean() * 100:.0f} % of records): RMS error "
                 f"{rms(vc - v[turn]):.2f}, median abs {np.median(np.abs(vc - v[turn])):.2f} m/s")
        print(line, flush=True)


if __name__ == "__main__":
    main()
