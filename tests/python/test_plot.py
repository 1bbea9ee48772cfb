"""Tests of `dkf plot` (src/cli/cmd_plot.cpp, src/cli/plot_results.py) on a short simulated run.

Run by CTest (tests/CMakeLists.txt, test cli.plot) as /usr/bin/python3 -m unittest test_plot, with
DKF_CLI the dkf program and DKF_SOURCE_DIR the source tree. Needs only the program and matplotlib,
not the Python module.
"""
import os
import pathlib
import shutil
import subprocess
import tempfile
import unittest

import matplotlib.image
import numpy as np

ROOT = pathlib.Path(os.environ.get("DKF_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("DKF_CLI", str(ROOT / "build" / "dkf"))
FIGURES = ("trajectory", "position_error", "error_sigma", "attitude", "biases", "nis")


def dkf(*args):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)


class PlotTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = pathlib.Path(tempfile.mkdtemp(prefix="dkf-plot-"))
        sim, cls.results = cls.tmp / "sim", cls.tmp / "results"
        # 60 s of the hidden-variable drive with one 10 s outage: every figure but the outage
        # study's has something to show.
        for args in (("simulate", "-c", ROOT / "config/sim/hidden_variable_test.yaml", "--duration", 60, "-o", sim),
                     ("ekf", "-c", ROOT / "config/sim/ekf/hidden_variable_drive1.yaml", "--data", sim,
                      "-o", cls.results, "--no-study", "--outages", "30:10")):
            r = dkf(*args)
            if r.returncode != 0:
                raise RuntimeError(f"dkf {args[0]} failed: {r.stderr}")
        cls.sim = sim

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assert_figure(self, path):
        self.assertTrue(path.is_file(), f"{path} not written")
        # Not an empty canvas: a figure with axes, lines and labels has many distinct colours and
        # a good share of non-white pixels.
        img = matplotlib.image.imread(path)[:, :, :3]
        self.assertGreater(img.shape[0] * img.shape[1], 200_000, path)
        self.assertGreater(len(np.unique(img.reshape(-1, 3), axis=0)), 50, path)
        self.assertGreater(np.mean(img.min(axis=2) < 0.9), 0.02, path)

    def test_every_figure_of_a_run_with_reference(self):
        out = self.tmp / "figures"
        r = dkf("plot", self.results, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in FIGURES:
            self.assert_figure(out / f"{name}.png")
        # Without an outage study there are no outage curves: a note, not a failure.
        self.assertFalse((out / "outage_errors.png").exists())
        self.assertIn("no outage_curves.csv", r.stdout)

    def test_run_without_reference_skips_the_error_figures(self):
        # As a run on data without a reference writes it: no errors.csv.
        bare = self.tmp / "no_reference"
        shutil.copytree(self.results, bare)
        (bare / "errors.csv").unlink()
        r = dkf("plot", bare)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("no errors.csv", r.stdout)
        for name in ("trajectory", "attitude", "biases", "nis"):
            self.assert_figure(bare / f"{name}.png")
        for name in ("position_error", "error_sigma"):
            self.assertFalse((bare / f"{name}.png").exists(), name)

    def test_refuses_a_folder_that_is_not_a_results_folder(self):
        r = dkf("plot", self.sim)  # the simulator's data set: imu.csv, gnss.csv, no solution.csv
        self.assertEqual(r.returncode, 2)
        self.assertIn(f"{self.sim} is not a dkf results folder", r.stderr)
        self.assertFalse(list(self.sim.glob("*.png")))
        r = dkf("plot", self.tmp / "missing")
        self.assertEqual(r.returncode, 2)
        self.assertIn("is not a folder", r.stderr)

    def test_says_what_is_missing_when_python_or_matplotlib_is(self):
        r = dkf("plot", self.results, "--python", self.tmp / "no-such-python")
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot run the Python interpreter", r.stderr)
        self.assertIn("--python", r.stderr)
        # An interpreter without matplotlib: Python with its site-packages off (-S).
        nosite = self.tmp / "python-without-site"
        nosite.write_text("#!/bin/sh\nexec /usr/bin/python3 -S \"$@\"\n")
        nosite.chmod(0o755)
        r = dkf("plot", self.results, "--python", nosite, "--out", self.tmp / "never")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("matplotlib is not installed", r.stderr)
        self.assertIn("python3-matplotlib", r.stderr)


if __name__ == "__main__":
    unittest.main()
