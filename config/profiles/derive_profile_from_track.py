#!/usr/bin/env python3
"""Derives a dkf motion profile (YAML) shaped like a recorded drive: the KITTI 100 Hz extract CSVs in
data/kitti/extract_100hz/. The drive is cut into windows; each window becomes a speed change (accelerate),
a heading change (turn, at the mean speed of the window) and a height change (climb), whichever exceed
their thresholds, so the profile follows the recorded speed, heading and height closely enough to be
"shaped like" the drive without copying its measurements.

  python3 config/profiles/derive_profile_from_track.py data/kitti/extract_100hz/2011_10_03_drive_0034_extract.csv \
      > config/profiles/kitti_0034_like.yaml
"""
import math
import sys


def main(path, window_s=8.0):
    rows = []
    with open(path) as f:
        header = None
        for line in f:
            if line.startswith('#'):
                continue
            if header is None:
                header = line.strip().split(',')
                continue
            rows.append(dict(zip(header, map(float, line.strip().split(',')))))
    t0 = rows[0]['t_s']
    step = 100  # 1 Hz
    pts = rows[::step]
    speed = [math.hypot(r['ve'], r['vn']) for r in pts]
    heading = [math.atan2(r['ve'], r['vn']) for r in pts]
    alt = [r['alt_m'] for r in pts]
    w = int(window_s)
    lines = ['# Shaped like KITTI raw 2011_10_03_drive_0034 (residential Karlsruhe, about 8 minutes): speed, heading',
             '# and height follow the recorded OXTS track in %g s windows. Derived by' % window_s,
             '# config/profiles/derive_profile_from_track.py from data/kitti/extract_100hz/' + path.split('/')[-1] + ';',
             '# the profile holds no measurement, only the coarse shape of the drive.',
             'name: kitti_0034_like',
             # From standstill (the recording starts rolling), so the profile can also be repeated.
             'start: {lat_deg: %.6f, lon_deg: %.6f, h_m: %.1f, yaw_deg: %.1f, speed_mps: 0.0}' % (
                 pts[0]['lat_deg'], pts[0]['lon_deg'], alt[0], math.degrees(heading[0])),
             'segments:',
             '  - stop: {dwell_s: 5.0}',
             '  - accelerate: {to_mps: %.1f, duration_s: 6.0}' % speed[0]]
    v = speed[0]
    h_model = alt[0]
    psi_model = heading[0]
    def change_speed(v_from, v_to, duration):
        if v_to < 0.3:
            lines.append('  - stop: {duration_s: %.1f}' % duration)
            return 0.0
        lines.append('  - accelerate: {to_mps: %.1f, duration_s: %.1f}' % (v_to, duration))
        return v_to

    max_lateral_mps2 = 3.0  # ordinary driving; the recorded corners are taken at this or less
    max_grade = 0.08
    for i in range(0, len(pts) - w, w):
        j = i + w
        v_end = round(speed[j], 1)
        moving = speed[j] > 1.0 and speed[i] > 1.0
        dpsi = math.degrees(math.remainder(heading[j] - psi_model, 2 * math.pi)) if moving else 0.0
        dh = alt[j] - h_model
        if v > 1.0 and abs(dpsi) > 4.0:
            # The corner takes the whole window, at a speed that keeps the lateral acceleration ordinary.
            rate = max(abs(dpsi) / (w - 1.0), 2.0)
            v_turn = round(max(1.5, min(max(v, v_end), max_lateral_mps2 / math.radians(rate))), 1)
            if abs(v_turn - v) > 0.3:
                v = change_speed(v, v_turn, 3.0)
            lines.append('  - turn: {angle_deg: %.1f, rate_dps: %.1f, ramp_s: 1.0}' % (dpsi, rate))
            psi_model += math.radians(dpsi)
            if abs(v_end - v) > 0.3:
                v = change_speed(v, v_end, 3.0)
            continue
        rest = float(w)
        if abs(v_end - v) > 0.3:
            v = change_speed(v, v_end, 3.0)
            rest -= 3.0
        if v > 1.0 and abs(dh) > 1.0 and rest >= 2.0:
            # Height changes wait for a window without a corner; road grades stay within 8 %, so a backlog
            # is worked off over several windows rather than in one steep climb.
            ramp = min(1.0, rest / 4)
            dh = max(-1.0, min(1.0, dh / (max_grade * v * (rest - ramp)))) * max_grade * v * (rest - ramp)
            lines.append('  - climb: {height_m: %.1f, duration_s: %.1f, ramp_s: %.1f}' % (dh, rest, ramp))
            h_model += round(dh, 1)
            rest = 0.0
        if rest > 0.5:
            if v > 0.0:
                lines.append('  - cruise: {duration_s: %.1f}' % rest)
            else:
                lines.append('  - stop: {dwell_s: %.1f}' % rest)
    if v > 0.0:
        lines.append('  - stop: {duration_s: 5.0, dwell_s: 5.0}')
    print('\n'.join(lines))


if __name__ == '__main__':
    main(sys.argv[1])
