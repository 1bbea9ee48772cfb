"""`dkf stream` against `dkf ekf` on the same records (docs/configuration.md, "dkf stream"): a recording
written as a record stream by `dkf convert --format stream` and run through `dkf stream` gives the rows of
`dkf ekf`'s solution.csv, on KITTI 2011_10_03_drive_0034 at 100 Hz (started from the reference, as dkf ekf
starts) and on the MEMS drive (aligned on the GNSS track by the stream itself, with the mounting and clock
offset dkf ekf estimated given). Agreement is to the printed digits: a value may differ by one unit of its
last digit where the degree round trip of the stream's angles moves the last bit of a double across a
rounding boundary. With every fix 0.05 s late (less than the 0.1 s between fixes), the row right after each
fix has arrived is the on-time row: the late fix was applied at its own time.

Plain unittest, no Python module needed: run by CTest (tests/CMakeLists.txt) with DKF_CLI, the dkf
program, and DKF_SOURCE_DIR, the source tree.
"""
import csv
import io
import os
import pathlib
import queue
import subprocess
import tempfile
import threading
import unittest

ROOT = pathlib.Path(os.environ.get("DKF_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("DKF_CLI", str(ROOT / "build" / "dkf"))
KITTI = "config/kitti_0034_100hz.yaml"
MEMS = "config/mems_0708_nhc.yaml"
# The mounting and clock offset dkf ekf estimates on the MEMS drive (its summary's data notes).
MEMS_GIVEN = ["--set", "align.mounting=given", "--set", "align.mounting_rpy_deg=[-179.48,6.43,-174.35]",
              "--set", "align.imu_time_offset_s=-0.120"]


def rows(text):
    r = list(csv.reader(io.StringIO(text)))
    return r[0], r[1:]


def last_digit_unit(text):
    """One unit of the last printed digit of a number as printed ('12.345' -> 0.001)."""
    mantissa = text.lower().split("e")[0]
    exp = int(text.lower().split("e")[1]) if "e" in text.lower() else 0
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 10.0 ** (exp - decimals)


class StreamParity(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = pathlib.Path(cls.tmp.name)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def run_cli(self, *args, stdin=None):
        p = subprocess.run([CLI, *args], cwd=ROOT, input=stdin, capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        return p

    def ekf_and_stream(self, config, extra, name, delay=None):
        out = self.dir / name
        self.run_cli("ekf", "-c", config, "--no-study", "--outages", "none", "-o", str(out), *extra)
        stream_file = self.dir / (name + ".stream")
        conv = ["convert", "--format", "stream", "-c", config, "--out", str(stream_file), *extra]
        if delay:
            conv += ["--gnss-delay", str(delay)]
        self.run_cli(*conv)
        streamed = self.run_cli("stream", "-c", config, "--set", "outages.list=[]", *extra,
                                stdin=stream_file.read_text())
        return rows((out / "solution.csv").read_text()), rows(streamed.stdout), streamed.stderr

    def assert_same_rows(self, ekf, stream, min_identical):
        (he, re_), (hs, rs) = ekf, stream
        self.assertEqual(len(re_), len(rs))
        cols = [(he.index(c), hs.index(c)) for c in hs if c in he]
        self.assertGreater(len(cols), 20)
        identical = 0
        for a, b in zip(re_, rs):
            same = True
            for i, j in cols:
                if a[i] != b[j]:
                    same = False
                    self.assertLessEqual(abs(float(a[i]) - float(b[j])), 1.01 * last_digit_unit(a[i]),
                                         f"t = {a[0]} s, {he[i]}: {a[i]} against {b[j]}")
            identical += same
        self.assertGreaterEqual(identical / len(re_), min_identical)
        return identical

    def test_kitti_100hz_from_the_reference(self):
        ekf, stream, err = self.ekf_and_stream(KITTI, [], "kitti")
        self.assertIn("started from the init record", err)
        self.assertGreater(len(ekf[1]), 47000)
        self.assert_same_rows(ekf, stream, 0.999)

    def test_mems_drive_aligned_by_the_stream(self):
        ekf, stream, err = self.ekf_and_stream(MEMS, MEMS_GIVEN, "mems")
        self.assertIn("aligned on the GNSS track at t = 38.76 s", err)
        self.assertEqual(ekf[1][0][0], stream[1][0][0])  # the same first epoch
        self.assert_same_rows(ekf, stream, 0.995)

    def test_late_fixes_are_applied_at_their_time(self):
        delay = 0.05
        _, on_time, _ = self.ekf_and_stream(KITTI, [], "kitti_on_time")
        _, late, err = self.ekf_and_stream(KITTI, [], "kitti_late", delay)
        self.assertIn("arrived late and were applied at their time", err)
        h, a = on_time
        _, b = late
        used = h.index("gnss_used")
        times = [float(r[0]) for r in a]
        compared = identical = 0
        k = 0
        for r in a:
            if r[used] != "1":
                continue
            # The first epoch at or after the fix's arrival.
            t_arrival = float(r[0]) + delay
            while k < len(times) and times[k] < t_arrival - 1e-9:
                k += 1
            if k == len(times):
                break
            compared += 1
            identical += a[k][1:4] == b[k][1:4]
        self.assertGreater(compared, 4000)
        self.assertGreaterEqual(identical / compared, 0.99)
        # Without the history every one of them would be stale: the filter ran free.
        p = self.run_cli("stream", "-c", KITTI, "--set", "outages.list=[]", "--fix-history", "0",
                         stdin=(self.dir / "kitti_late.stream").read_text())
        self.assertRegex(p.stderr, r"0 GNSS fixes used \([0-9]+ stale")

    def test_held_rows_are_the_same_rows_and_leave_before_the_stream_waits(self):
        # --flush-every 64 on a replayed file: the same bytes as a row at a time, written in batches.
        stream_file = self.dir / "kitti.stream"
        if not stream_file.exists():
            self.run_cli("convert", "--format", "stream", "-c", KITTI, "--out", str(stream_file))
        text = stream_file.read_text()
        one = self.run_cli("stream", "-c", KITTI, "--set", "outages.list=[]", stdin=text)
        held = self.run_cli("stream", "-c", KITTI, "--set", "outages.list=[]", "--flush-every", "64",
                            stdin=text)
        self.assertEqual(held.stdout, one.stdout)
        self.assertIn("read to row formatted", held.stderr)
        self.assertIn("read to row written", one.stderr)
        # Live: lines arrive one at a time and the stream waits between them, so each row comes out
        # before the next line is sent, although fewer than 64 are held.
        lines = text.splitlines(keepends=True)
        p = subprocess.Popen([CLI, "stream", "-c", KITTI, "--set", "outages.list=[]", "--flush-every", "64",
                              "-q"], cwd=ROOT, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                             bufsize=1)
        got = queue.Queue()
        threading.Thread(target=lambda: [got.put(r) for r in iter(p.stdout.readline, "")], daemon=True).start()

        def next_row():
            try:
                return got.get(timeout=20)
            except queue.Empty:
                self.fail("no row came out although the stream waits for its next line")

        try:
            header = next_row()
            self.assertTrue(header.startswith("time_s,"), header)
            sent = 0
            rows_seen = 0
            for line in lines[:300]:
                p.stdin.write(line)
                p.stdin.flush()
                sent += 1
                if line.startswith("imu") and sent > 20:
                    # The row of this record is written without more input.
                    row = next_row()
                    self.assertRegex(row, r"^[0-9.]+,")
                    rows_seen += 1
            self.assertGreater(rows_seen, 200)
        finally:
            p.stdin.close()
            p.wait(timeout=60)
        self.assertEqual(p.returncode, 0)


if __name__ == "__main__":
    unittest.main()
