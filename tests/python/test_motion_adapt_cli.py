"""`motion_adapt:` through the programs (docs/motion.md, "Online adaptation"): on a short simulated drive
streamed into `dkf stream`, the section switched off explicitly gives the solution of no section to the byte
(off by default changes nothing), switched on it runs to the end; a wrong key is refused naming the file,
the line and the key, with the usage exit status 2; `dkf ekf` says that the measurements are adapted.

Plain unittest, no Python module needed: run by CTest (tests/CMakeLists.txt) with DKF_CLI, the dkf
program, and DKF_SOURCE_DIR, the source tree.
"""
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(os.environ.get("DKF_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("DKF_CLI", str(ROOT / "build" / "dkf"))


class MotionAdaptCli(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = pathlib.Path(cls.tmp.name)
        subprocess.run([CLI, "simulate", "-c", str(ROOT / "config/sim/city_industrial.yaml"), "-o",
                        str(cls.dir / "sim"), "--duration", "90"], check=True, capture_output=True)
        cls.records = subprocess.run([sys.executable, str(ROOT / "tools/dkf_csv_to_stream.py"),
                                      str(cls.dir / "sim")], check=True, capture_output=True).stdout

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def stream(self, yaml_text):
        cfg = self.dir / "c.yaml"
        cfg.write_text(yaml_text)
        return subprocess.run([CLI, "stream", "-c", str(cfg)], input=self.records, capture_output=True)

    def test_off_changes_nothing_and_on_runs(self):
        base = "filter: {nhc_sigma_mps: 0.1}\n"
        none = self.stream(base)
        off = self.stream(base + "motion_adapt: {enabled: false}\n")
        on = self.stream(base + "motion_adapt: {enabled: true, warmup_s: 5, extrapolation_s: 10}\n")
        for r in (none, off, on):
            self.assertEqual(r.returncode, 0, r.stderr.decode())
        self.assertEqual(none.stdout, off.stdout)
        self.assertEqual(len(on.stdout.splitlines()), len(none.stdout.splitlines()))

    def test_wrong_key_is_refused_naming_it(self):
        r = self.stream("filter: {nhc_sigma_mps: 0.1}\nmotion_adapt: {enable: true}\n")
        self.assertEqual(r.returncode, 2)
        err = r.stderr.decode()
        self.assertIn("c.yaml:2", err)
        self.assertIn("motion_adapt.enable", err)

    def test_ekf_says_it_adapts(self):
        r = subprocess.run([CLI, "ekf", "-d", str(self.dir / "sim"), "--format", "dkf_csv", "--no-study",
                            "--nhc", "0.1", "--set", "motion_adapt.enabled=true", "-o", str(self.dir / "ekf")],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("adapted online while GNSS is available (motion_adapt)", r.stdout)


if __name__ == "__main__":
    unittest.main()
