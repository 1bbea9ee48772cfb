#!/usr/bin/python3
"""The consider update (dkf ekf --set experimental.motion_corrects_position=false) on the leave-one-out folds of docs/motion.md.

  /usr/bin/python3 tools/motion_loo_consider.py SWEEP/100hz OUT [--dkf build/dkf] [--keeps heading]

SWEEP/100hz: a scripts/motion_loo.sh sweep's folder of one rate (one folder per test drive, with its
fold.json and the IMU-only runs imu_motion_tuned and imu_fixed_nhc_vframe). Each of those runs' own
command line is run again with and without the flag, on the fold's test drive and on its validation
drive. The rule, fixed before running: per fold and variant, the flag is used where it lowers the
validation drive's t_rel. Prints the tables of docs/motion.md and writes OUT/results.json. --keeps: what the
consider update leaves (position: experimental.motion_corrects_position, the default; heading:
experimental.motion_corrects_heading).
"""
import argparse
import json
import os
import shlex
import subprocess
import sys

import numpy as np

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("root")
ap.add_argument("out")
ap.add_argument("--dkf", default="build/dkf")
ap.add_argument("--keeps", default="position", choices=["position", "heading"])
cli = ap.parse_args()
root, out = cli.root, cli.out
if not os.path.isdir(root):
    sys.exit(f"motion_loo_consider: {root}: no such folder")
res = {}
for test in sorted(os.listdir(root)):
    fold = json.load(open(f'{root}/{test}/fold.json'))
    val = fold['val']
    for variant in ['imu_motion_tuned', 'imu_fixed_nhc_vframe']:
        cl = json.load(open(f'{root}/{test}/{variant}/summary.json'))['command_line']
        args = shlex.split(cl)[1:]
        for flag in [False, True]:
            for drive in [test, val]:
                a = list(args)
                i = a.index('-d'); a[i + 1] = f'data/kitti/extract_100hz/{drive}_extract.csv'
                i = a.index('-o'); a[i + 1] = f'{out}/{test}/{variant}_{int(flag)}_{drive}'
                if flag: a += ['--set', f'experimental.motion_corrects_{cli.keeps}=false']
                r = subprocess.run([cli.dkf] + a, capture_output=True, text=True)
                if r.returncode != 0: sys.exit(r.stderr)
                j = json.load(open(f'{out}/{test}/{variant}_{int(flag)}_{drive}/summary.json'))['odometry']
                res[(test, variant, flag, 'test' if drive == test else 'val')] = j['t_rel_pct']
rows = {}
for variant in ['imu_motion_tuned', 'imu_fixed_nhc_vframe']:
    print(variant)
    print('| test drive | val drive | test off | test on | val off | val on | chosen | test chosen |')
    print('|---|---|---:|---:|---:|---:|---|---:|')
    acc = []
    for test in sorted(os.listdir(root)):
        val = json.load(open(f'{root}/{test}/fold.json'))['val']
        g = lambda f, k: res[(test, variant, f, k)]
        use = g(True, 'val') < g(False, 'val')
        acc.append([g(False, 'test'), g(True, 'test'), g(use, 'test')])
        print(f'| {test} | {val} | {g(False,"test"):.2f} | {g(True,"test"):.2f} | {g(False,"val"):.2f} | {g(True,"val"):.2f} | {"on" if use else "off"} | {g(use,"test"):.2f} |')
    m = np.mean(acc, axis=0)
    print(f'| **mean** | | {m[0]:.2f} | {m[1]:.2f} | | | | {m[2]:.2f} |')
    rows[variant] = acc
json.dump({f'{k[0]}|{k[1]}|{int(k[2])}|{k[3]}': v for k, v in res.items()}, open(os.path.join(out, 'results.json'), 'w'), indent=1)
