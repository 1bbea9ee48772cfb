#!/usr/bin/python3
"""Turns a dkf CSV data set (imu.csv, gnss.csv, truth.csv; docs/formats.md) into the record stream that
`dkf stream` reads: an init line from the first truth row, then imu and gnss lines in time order.

Usage: tools/dkf_csv_to_stream.py FOLDER > records.txt
       tools/dkf_csv_to_stream.py FOLDER | build/dkf stream -c config/... > solution.csv
"""
import csv
import sys
from pathlib import Path


def rows(path, header=None):
    with open(path) as f:
        for r in csv.reader(line for line in f if not line.startswith("#")):
            if r and r[0].strip() == "t_s":
                if header is not None:
                    header.extend(c.strip() for c in r)
            elif r:
                yield r


def imu_rates(path):
    """imu.csv rows as rates: increment files (dthx_rad...) are divided by their interval."""
    header = []
    prev_t = None
    for r in rows(path, header):
        t = float(r[0])
        if header and header[1].startswith("dth"):
            if prev_t is None:
                prev_t = t
                continue
            dt = t - prev_t
            prev_t = t
            r = [r[0]] + [repr(float(x) / dt) for x in r[1:7]]
        yield r


def main(folder):
    folder = Path(folder)
    truth = next(rows(folder / "truth.csv"))
    out = sys.stdout
    out.write("init," + ",".join(truth[:10]) + "\n")
    imu = [("imu", float(r[0]), r) for r in imu_rates(folder / "imu.csv")]
    gnss = [("gnss", float(r[0]), r) for r in rows(folder / "gnss.csv")]
    # A fix is handed over before the IMU record at the same time (as a live receiver delivers it).
    for kind, _, r in sorted(imu + gnss, key=lambda x: (x[1], x[0] == "imu")):
        out.write(kind + "," + ",".join(r) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
