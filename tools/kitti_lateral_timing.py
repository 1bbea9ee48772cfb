#!/usr/bin/env python3
"""Where the KITTI reference's lateral velocity comes from (docs/motion.md, "The constrained point").

For each 100 Hz extract CSV: the reference velocity turned into the body frame (v_b = C_bn^T v_n, the OXTS
roll/pitch/yaw; body x forward, y left, z up as in the file), over the records faster than 2 m/s forward,
fitted two ways:
  lever   v_y = a + b w_z        (an IMU behind the point that does not slip: d = -b)
  timing  v_y = a + c v_x w_z    (the velocity lagging the attitude: dt = -c)
and the attitude shift (from -150 to +150 ms) that makes the lateral velocity smallest. Prints one line
per drive: the RMS lateral velocity left by each, d, dt and the best shift.

Usage: /usr/bin/python3 tools/kitti_lateral_timing.py data/kitti/extract_100hz/*_extract.csv
"""
import sys

import numpy as np


def read(path):
    lines = [line for line in open(path) if not line.startswith("#")]
    return np.genfromtxt(lines, delimiter=",", names=True)


def body_velocity(roll, pitch, yaw, v_enu):
    """v_b = R^T v with R = Rz(yaw) Ry(pitch) Rx(roll), the KITTI OXTS convention (body to ENU)."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    R = np.empty((len(roll), 3, 3))
    R[:, 0] = np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], 1)
    R[:, 1] = np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], 1)
    R[:, 2] = np.stack([-sp, cp * sr, cp * cr], 1)
    return np.einsum("kji,kj->ki", R, v_enu)


def fit(columns, y):
    A = np.stack([np.ones_like(y)] + columns, 1)
    c = np.linalg.lstsq(A, y, rcond=None)[0]
    return c, float(np.sqrt(np.mean((y - A @ c) ** 2)))


def main(paths):
    if not paths:
        sys.exit(__doc__)
    for path in paths:
        d = read(path)
        v_enu = np.stack([d["ve"], d["vn"], d["vu"]], 1)
        v = body_velocity(d["roll"], d["pitch"], d["yaw"], v_enu)
        edge = 16  # records at either end left out, so that every shift has the same records
        use = v[:, 0] > 2.0
        use[:edge] = use[-edge:] = False
        wz, vy, vx = d["wz"][use], v[use, 1], v[use, 0]
        raw = float(np.sqrt(np.mean((vy - vy.mean()) ** 2)))
        c_lever, rms_lever = fit([wz], vy)
        c_timing, rms_timing = fit([vx * wz], vy)
        best = None
        for k in range(-15, 16):  # attitude of record i + k against velocity of record i
            att = [np.roll(d[n], -k) for n in ("roll", "pitch", "yaw")]
            y = body_velocity(*att, v_enu)[use, 1]
            rms = float(np.sqrt(np.mean((y - y.mean()) ** 2)))
            if best is None or rms < best[1]:
                best = (k * 10, rms)
        name = path.rsplit("/", 1)[-1].replace("_extract.csv", "")
        print(f"{name}: mean speed {vx.mean():5.1f} m/s, lateral RMS {raw:.3f} m/s; lever fit {rms_lever:.3f} "
              f"(d = {-c_lever[1]:+.2f} m); timing fit {rms_timing:.3f} (dt = {-c_timing[1] * 1000:+.0f} ms); "
              f"attitude shifted {best[0]:+d} ms: {best[1]:.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
