"""Tests of the Python module dkf (docs/python.md): data loading, the EKF, the deep EKF, errors.

Run by CTest (tests/python/CMakeLists.txt) as /usr/bin/python3 -m unittest test_bindings, with the
build's module folder on PYTHONPATH and the source tree as the working directory.
"""
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np

import dkf

ROOT = pathlib.Path(os.environ.get("DKF_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
KITTI_10HZ = ROOT / "config" / "kitti_0034_10hz.yaml"
KITTI_DATA = ROOT / "data" / "kitti" / "raw_sync" / "2011_10_03_drive_0034_oxts"


def setUpModule():
    # The configurations name their data relative to the repository, as the CLI reads them.
    os.chdir(ROOT)


def horizontal_rms(result, mask=None):
    ok = result.error_valid if mask is None else (result.error_valid & mask)
    e = result.pos_error_ned_m[ok, :2]
    return float(np.sqrt(np.mean(np.sum(e * e, axis=1))))


def normal_gravity_mps2(lat_rad):
    # Somigliana's WGS-84 normal gravity on the ellipsoid: what a level, resting accelerometer
    # measures (upwards, hence -g along the FRD z axis).
    s2 = math.sin(lat_rad) ** 2
    return 9.7803253359 * (1 + 0.00193185265241 * s2) / math.sqrt(1 - 0.00669437999013 * s2)


def ran(test, args):
    """Runs the CLI with args and expects success (standard error shown otherwise); returns the result."""
    r = subprocess.run(args, capture_output=True, text=True)
    test.assertEqual(r.returncode, 0, r.stderr)
    return r


def refused(test, args, *fragments):
    """Runs the CLI with args and expects a failure whose standard error contains every fragment."""
    r = subprocess.run(args, capture_output=True, text=True)
    test.assertNotEqual(r.returncode, 0, f"{args} succeeded")
    for f in fragments:
        test.assertIn(f, r.stderr)


def small_motion_model(cli, path):
    """A motion model trained for one epoch on the first 200 s of the 10 Hz drive (plumbing tests)."""
    subprocess.run([cli, "motion", "train", "-c", str(KITTI_10HZ), "--train", "@0:200", "--epochs", "1",
                    "-o", str(path)], check=True, capture_output=True)
    return path


class KittiTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cfg = dkf.load_config(KITTI_10HZ)
        cls.ds = dkf.load_dataset(cls.cfg)

    def test_dataset_arrays(self):
        ds = self.ds
        n = ds.imu.shape[0]
        self.assertGreater(n, 4000)
        self.assertEqual(ds.imu.shape, (n, 7))
        self.assertEqual(ds.gnss.shape[1], 13)
        self.assertEqual(ds.reference.shape[1], 10)
        self.assertEqual(len(dkf.Dataset.IMU_COLUMNS), 7)
        self.assertEqual(ds.imu_kind, "rate")
        for a in (ds.imu, ds.gnss, ds.reference):
            self.assertTrue(np.all(np.isfinite(a)))
        # KITTI 0034 is in Karlsruhe; the accelerometer sees about 1 g.
        self.assertAlmostEqual(float(ds.reference[0, 1]), 49.0, delta=0.2)
        self.assertAlmostEqual(float(np.median(np.linalg.norm(ds.imu[:, 4:7], axis=1))), 9.81, delta=0.3)
        # The path form loads the same data.
        self.assertEqual(dkf.load_dataset(KITTI_DATA).imu.shape, ds.imu.shape)

    def test_ekf_with_gnss(self):
        r = dkf.run_ekf(self.ds, self.cfg, outages=[], study=False)
        n = len(r)
        self.assertGreater(n, 4000)
        for name, cols in [("v_ned_mps", 3), ("rpy_deg", 3), ("bias_acc_mps2", 3), ("bias_gyro_radps", 3),
                           ("sigma", 15), ("pos_error_ned_m", 3), ("vel_error_ned_mps", 3), ("att_error_deg", 3)]:
            self.assertEqual(getattr(r, name).shape, (n, cols), name)
        for name in ("t_s", "lat_deg", "lon_deg", "h_m", "nis", "gnss_used", "in_outage", "error_valid"):
            self.assertEqual(getattr(r, name).shape, (n,), name)
        self.assertTrue(np.all(np.diff(r.t_s) > 0))
        for a in (r.lat_deg, r.lon_deg, r.h_m, r.v_ned_mps, r.rpy_deg, r.sigma):
            self.assertTrue(np.all(np.isfinite(a)))
        self.assertTrue(np.all(r.sigma > 0))
        self.assertGreater(r.error_valid.mean(), 0.99)
        self.assertFalse(r.in_outage.any())
        rms = horizontal_rms(r)
        self.assertLess(rms, 2.0)
        self.assertAlmostEqual(rms, r.rmse_horiz_with_gnss_m, delta=0.01)
        self.assertEqual(r.stats["epochs"], n)
        self.assertGreater(r.stats["gnss_used"], 0.9 * n)
        self.assertEqual(r.stats["imu_screening"]["input_records"], self.ds.imu.shape[0])
        self.assertIn("EKF", r.summary())

    def test_outage_increases_error(self):
        with_gnss = dkf.run_ekf(self.ds, self.cfg, outages=[], study=False)
        r = dkf.run_ekf(self.ds, self.cfg, outages=[(100.0, 30.0)], study=False)
        self.assertEqual(len(r.outages), 1)
        o = r.outages[0]
        self.assertEqual((o["start_s"], o["length_s"]), (100.0, 30.0))
        inside = (r.t_s >= 100.0) & (r.t_s < 130.0)
        self.assertTrue(np.array_equal(r.in_outage & r.gnss_due, inside & r.gnss_due))
        # 30 s of dead reckoning drifts metres; with GNSS the filter stays at decimetres.
        self.assertGreater(o["horiz_end_m"], 1.0)
        self.assertGreater(o["horiz_end_m"], 5 * with_gnss.rmse_horiz_with_gnss_m)
        self.assertGreater(horizontal_rms(r, inside), 3 * horizontal_rms(with_gnss, inside))
        # Its position sigma grows during the outage and shrinks once GNSS is back.
        k_end = int(np.searchsorted(r.t_s, 130.0)) - 1
        self.assertGreater(r.sigma[k_end, 0], 3 * with_gnss.sigma[k_end, 0])

    def test_outage_study(self):
        cfg = self.cfg.copy()
        cfg.study_lengths_s = [10.0]
        cfg.study_per_length = 3
        cfg.study_last_end_s = 150.0
        r = dkf.run_ekf(self.ds.slice(0.0, 200.0), cfg, outages=[], study=True)
        self.assertEqual(len(r.study), 3)
        self.assertEqual(len(r.study_summary), 1)
        self.assertEqual(r.study_summary[0]["count"], 3)
        for s in r.study:
            self.assertEqual(s["length_s"], 10.0)
            self.assertEqual(s["t_since_start_s"].shape, s["horiz_m"].shape)
            self.assertTrue(0.0 < s["horiz_end_m"] < 50.0)
            self.assertLessEqual(s["start_s"] + s["length_s"], 150.0)
        self.assertEqual(self.cfg.study_per_length, 10, "copy() must leave the original alone")

    def test_slice_and_round_trip(self):
        part = self.ds.slice(50.0, 80.0)
        self.assertTrue(np.all((part.imu[:, 0] >= 50.0) & (part.imu[:, 0] < 80.0)))
        r = dkf.run_ekf(part, self.cfg, outages=[], study=False)
        self.assertAlmostEqual(float(r.t_s[0]), 50.0, delta=0.2)
        self.assertLess(horizontal_rms(r), 2.0)
        copy = dkf.Dataset.from_arrays(imu=part.imu, gnss=part.gnss, reference=part.reference)
        np.testing.assert_allclose(copy.imu, part.imu, rtol=0, atol=0)
        np.testing.assert_allclose(copy.gnss, part.gnss, rtol=0, atol=1e-9)
        np.testing.assert_allclose(copy.reference, part.reference, rtol=0, atol=1e-7)

    @unittest.skipUnless(os.environ.get("DKF_CLI"), "DKF_CLI (the dkf program) not given")
    def test_same_numbers_as_cli(self):
        # The module calls the library the CLI calls: `dkf ekf` gives the same result, to the bit.
        r = dkf.run_ekf(self.ds, self.cfg, outages=[(100.0, 30.0)], study=False)
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([os.environ["DKF_CLI"], "ekf", "-c", str(KITTI_10HZ), "--outages", "100:30",
                            "--no-study", "-o", d], check=True, capture_output=True)
            summary = json.loads((pathlib.Path(d) / "summary.json").read_text())
        self.assertEqual(summary["epochs"], len(r))
        self.assertEqual(summary["rmse_with_gnss_m"]["horizontal"], r.rmse_horiz_with_gnss_m)
        self.assertEqual(summary["outages"][0]["horiz_end_m"], r.outages[0]["horiz_end_m"])

    def test_motion_model_imu_only_same_as_cli(self):
        # A motion model (one epoch of training on the drive itself: only the plumbing is tested),
        # dead reckoning with its learned measurements from Python and from `dkf ekf --imu-only`.
        with tempfile.TemporaryDirectory() as d:
            model = pathlib.Path(d) / "m.dkfm"
            subprocess.run([os.environ["DKF_CLI"], "motion", "train", "-c", str(KITTI_10HZ), "--train",
                            str(KITTI_DATA), "--epochs", "1", "-o", str(model)], check=True, capture_output=True)
            r = dkf.run_ekf(self.ds, self.cfg, outages=[], study=False, motion_model=model, imu_only=True)
            subprocess.run([os.environ["DKF_CLI"], "ekf", "-c", str(KITTI_10HZ), "--imu-only", "--motion-model",
                            str(model), "--no-study", "-o", str(pathlib.Path(d) / "out")], check=True,
                           capture_output=True)
            summary = json.loads((pathlib.Path(d) / "out" / "summary.json").read_text())
            self.assertEqual(summary["odometry"]["t_rel_pct"], r.odometry["t_rel_pct"])
            self.assertEqual(summary["odometry"]["r_rel_deg_per_100m"], r.odometry["r_rel_deg_per_100m"])
            self.assertGreater(r.stats["motion_updates"], 1000)
            self.assertEqual(r.stats["gnss_used"], 0)
            # The configuration's motion: section alone gives the same run (run_ekf used to ignore
            # it and run the fixed constraint without a word).
            cfg_m = dkf.load_config(KITTI_10HZ, set=[f"motion.model={model}"])
            r_cfg = dkf.run_ekf(self.ds, cfg_m, outages=[], study=False, imu_only=True)
            self.assertEqual(r_cfg.odometry["t_rel_pct"], r.odometry["t_rel_pct"])
            self.assertEqual(r_cfg.stats["motion_updates"], r.stats["motion_updates"])
            # Without a motion model the IMU-only run is another solution.
            free = dkf.run_ekf(self.ds, self.cfg, outages=[], study=False, imu_only=True)
            self.assertNotEqual(free.odometry["t_rel_pct"], r.odometry["t_rel_pct"])
            # A model for another rate is refused naming the file.
            ds100 = dkf.load_dataset(ROOT / "data" / "kitti" / "extract_100hz" / "2011_10_03_drive_0034_extract.csv",
                                     format="kitti_csv")
            with self.assertRaisesRegex(ValueError, "m.dkfm"):
                dkf.run_ekf(ds100, self.cfg, study=False, motion_model=model, imu_only=True)

    def test_filter_noise_factors_travel_from_tune_to_both_runs(self):
        # `dkf motion tune`, tune_mode filter_noise (five evaluations: only the plumbing is tested) writes
        # factors into the model; `dkf ekf` and run_ekf both apply them (the same t_rel, to the bit),
        # the summary says so, and the run differs from the model without them.
        cli = os.environ["DKF_CLI"]
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            base = small_motion_model(cli, d / "m.dkfm")
            tuned = d / "n.dkfm"
            ran(self, [cli, "motion", "tune", "-c", str(KITTI_10HZ), "--model", str(base), "--train",
                       "@0:200", "--set", "experimental.tune_evaluations=5", "--set", "experimental.tune_step=0.7",
                       "--set", "experimental.tune_mode=filter_noise",
                       "-o", str(tuned), "--report", str(d / "t.json")])
            factors = json.loads((d / "t.json").read_text())["filter_noise_factors_best"]
            self.assertEqual(set(factors), {"arw", "vrw", "gyro_bias", "acc_bias"})
            # On this window the search moves off the start (measured: t_rel 1.97 -> 1.89 %).
            self.assertTrue(any(v != 1.0 for v in factors.values()), factors)
            out = ran(self, [cli, "ekf", "-c", str(KITTI_10HZ), "--imu-only", "--motion-model", str(tuned),
                             "--no-study", "-o", str(d / "out")])
            self.assertIn("IMU error model scaled by the motion model's factors", out.stdout)
            summary = json.loads((d / "out" / "summary.json").read_text())
            self.assertTrue(any("IMU error model scaled" in n for n in summary["data_notes"]))
            r = dkf.run_ekf(self.ds, self.cfg, outages=[], study=False, motion_model=tuned, imu_only=True)
            self.assertEqual(summary["odometry"]["t_rel_pct"], r.odometry["t_rel_pct"])
            plain = dkf.run_ekf(self.ds, self.cfg, outages=[], study=False, motion_model=base, imu_only=True)
            self.assertNotEqual(plain.odometry["t_rel_pct"], r.odometry["t_rel_pct"])
            # An unknown tune_mode (one key: two modes cannot be asked at once) and bad numbers are
            # refused in words.
            refused(self, [cli, "motion", "tune", "-c", str(KITTI_10HZ), "--model", str(base), "--train", "@0:200",
                           "--set", "experimental.tune_mode=both", "-o", str(d / "x.dkfm")],
                    "experimental.tune_mode: 'both' is not one of learned, fixed, filter_noise, network")
            for opt, val, words in (("--nhc", "-1", "must be 0 or more, got -1"),
                                    ("--set", "filter.gnss_downweight_below_chi2=abc", "expected a number, got 'abc'")):
                refused(self, [cli, "ekf", "-c", str(KITTI_10HZ), opt, val, "-o", str(d / "y")], opt, words)

    def test_motion_tune_on_the_outage_study(self):
        # `dkf motion tune`, tune_objective outages (three evaluations: the plumbing) scores the training
        # drive's outage study: its report holds the outage score, and that score at the start is the
        # geometric mean of the 30 s and 60 s medians that `dkf ekf` reports for the same model and
        # data; the model says what it was tuned on. A drive too short for such outages, a bad
        # objective and bad lengths are refused in words.
        cli = os.environ["DKF_CLI"]
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            base = small_motion_model(cli, d / "m.dkfm")
            tune = [cli, "motion", "tune", "-c", str(KITTI_10HZ), "--model", str(base), "--set",
                    "experimental.tune_evaluations=3"]
            outages = ["--set", "experimental.tune_objective=outages"]
            run = ran(self, tune + ["--train", str(KITTI_DATA)] + outages + ["-o", str(d / "o.dkfm"),
                                    "--report", str(d / "o.json")])
            self.assertIn("outage score", run.stdout)
            rep = json.loads((d / "o.json").read_text())
            self.assertEqual(rep["objective"], "outages")
            self.assertEqual(rep["objective_lengths_s"], [30.0, 60.0])
            self.assertNotIn("train_mean_t_rel_pct_start", rep)
            ran(self, [cli, "ekf", "-c", str(KITTI_10HZ), "--motion-model", str(base), "--motion-use", "nhc",
                       "-o", str(d / "study")])
            med = {int(x["length_s"]): x["median_horiz_end_m"]
                   for x in json.loads((d / "study" / "summary.json").read_text())["outage_study"]}
            self.assertAlmostEqual(rep["train_mean_outage_score_m_start"], (med[30] * med[60]) ** 0.5, places=9)
            meta = [l for l in (d / "o.dkfm").read_bytes().split(b"\n") if l.startswith(b"meta motion.tuned_on ")]
            self.assertEqual(len(meta), 1)
            self.assertIn(b"outage study medians (30, 60 s)", meta[0])
            refused(self, tune + ["--train", "@0:40"] + outages + ["-o", str(d / "x.dkfm")],
                    "no training drive has outages")
            imu_only_cfg = d / "imu_only.yaml"
            imu_only_cfg.write_text(KITTI_10HZ.read_text().replace("\nfilter:\n", "\nfilter:\n  imu_only: true\n", 1))
            refused(self, [cli, "motion", "tune", "-c", str(imu_only_cfg), "--model", str(base), "--train", "@0:200"] +
                    outages + ["-o", str(d / "x.dkfm")],
                    "imu_only.yaml: experimental.tune_objective outages needs GNSS")
            for key, val in (("experimental.tune_objective", "speed"), ("experimental.tune_objective_lengths_s", "[-30]")):
                refused(self, tune + ["--train", "@0:40", "--set", f"{key}={val}", "-o", str(d / "x.dkfm")], key)

    def test_motion_tune_trains_the_networks_sigma_rows(self):
        # `dkf motion tune`, tune_mode network (the fewest evaluations BOBYQA takes) changes only the head's
        # lateral and vertical rows; the training t_rel it reports for its best point is what
        # `dkf ekf --imu-only` gives with the model it wrote; the model says what it was trained on.
        # Too few evaluations and a step beyond the bound are refused in words.
        cli = os.environ["DKF_CLI"]
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            base = small_motion_model(cli, d / "m.dkfm")
            tune = [cli, "motion", "tune", "-c", str(KITTI_10HZ), "--model", str(base), "--train", str(KITTI_DATA),
                    "--set", "experimental.tune_mode=network"]
            ran(self, tune + ["--set", "experimental.tune_evaluations=134", "-o", str(d / "n.dkfm"), "--report",
                              str(d / "n.json")])
            rep = json.loads((d / "n.json").read_text())
            self.assertEqual(rep["mode"], "network")
            self.assertEqual(rep["network_parameters"], 66)  # 2 rows of 32 weights and their biases
            self.assertEqual(len(rep["head_delta_best"]), 66)
            self.assertEqual(len(rep["trace"]), 134)
            # Against a baseline measured apart from the tuner: the untuned model through `dkf ekf`.
            # Its t_rel is the trace's start, and the tuned rows must do better than it.
            ran(self, [cli, "ekf", "-c", str(KITTI_10HZ), "--imu-only", "--motion-model", str(base),
                       "--motion-use", "nhc", "--no-study", "-o", str(d / "untuned")])
            untuned = json.loads((d / "untuned" / "summary.json").read_text())["odometry"]["t_rel_pct"]
            self.assertAlmostEqual(rep["train_mean_t_rel_pct_start"], untuned, places=9)
            self.assertLess(rep["train_mean_t_rel_pct_best"], untuned)
            self.assertTrue(any(v != 0.0 for v in rep["head_delta_best"]))
            self.assertEqual(rep["best"], rep["start"])  # the calibration is kept
            ran(self, [cli, "ekf", "-c", str(KITTI_10HZ), "--imu-only", "--motion-model",
                       str(d / "n.dkfm"), "--motion-use", "nhc", "--no-study", "-o", str(d / "out")])
            t_rel = json.loads((d / "out" / "summary.json").read_text())["odometry"]["t_rel_pct"]
            self.assertAlmostEqual(t_rel, rep["train_mean_t_rel_pct_best"], places=9)
            meta = [l for l in (d / "n.dkfm").read_bytes().split(b"\n") if l.startswith(b"meta motion.network_tuned_on ")]
            self.assertEqual(len(meta), 1)
            refused(self, tune + ["--set", "experimental.tune_evaluations=100", "-o", str(d / "x.dkfm")],
                    "experimental.tune_evaluations 100", "needs at least 134 evaluations")
            refused(self, tune + ["--set", "experimental.tune_step=2", "-o", str(d / "x.dkfm")],
                    "experimental.tune_step 2", "experimental.tune_network_bound 1")

    def test_consider_updates_are_said_in_the_summary(self):
        # experimental.motion_corrects_position / _heading: false change what the constraint corrects: the
        # summary's notes say which, the run differs from the ordinary one, and without a constraint
        # nothing is said.
        cli = os.environ["DKF_CLI"]
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            base = [cli, "ekf", "-c", str(KITTI_10HZ), "--no-study", "--imu-only"]
            runs = {}
            keeps_heading = ["--set", "experimental.motion_corrects_heading=false"]
            keeps_position = ["--set", "experimental.motion_corrects_position=false"]
            for name, extra in (("plain", ["--nhc", "0.1"]), ("heading", ["--nhc", "0.1", *keeps_heading]),
                                ("both", ["--nhc", "0.1", *keeps_heading, *keeps_position]),
                                ("none", ["--nhc", "0", *keeps_heading])):
                ran(self, base + extra + ["-o", str(d / name)])
                runs[name] = json.loads((d / name / "summary.json").read_text())
            said = lambda n: [x for x in runs[n]["data_notes"] if "consider update" in x]
            self.assertEqual(said("plain"), [])
            self.assertEqual(said("none"), [])
            self.assertEqual(len(said("heading")), 1)
            self.assertIn("leave the heading uncorrected", said("heading")[0])
            self.assertIn("leave the position and the heading uncorrected", said("both")[0])
            self.assertNotEqual(runs["plain"]["odometry"]["t_rel_pct"], runs["heading"]["odometry"]["t_rel_pct"])

    def test_motion_train_with_bias_augmentation(self):
        # experimental.train_augment_* perturbs the training inputs of `dkf motion train` only: the
        # report says what was asked, the network differs from the one trained without it, and a
        # negative sigma is refused naming the option and the key.
        cli = os.environ["DKF_CLI"]
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            plain = small_motion_model(cli, d / "plain.dkfm")
            aug = d / "aug.dkfm"
            ran(self, [cli, "motion", "train", "-c", str(KITTI_10HZ), "--train", "@0:200", "--epochs", "1",
                       "--set", "experimental.train_augment_gyro_bias_radps=0.001",
                       "--set", "experimental.train_augment_acc_bias_mps2=0.05", "-o", str(aug),
                       "--report", str(d / "a.json")])
            rep = json.loads((d / "a.json").read_text())["augment"]
            self.assertEqual(rep, {"gyro_bias_radps": 0.001, "acc_bias_mps2": 0.05, "gyro_noise_radps": 0.0,
                                   "acc_noise_mps2": 0.0})
            self.assertNotEqual(plain.read_bytes(), aug.read_bytes())
            refused(self, [cli, "motion", "train", "-c", str(KITTI_10HZ), "--train", "@0:200", "--set",
                           "experimental.train_augment_acc_noise_mps2=-0.1", "-o", str(d / "x.dkfm")],
                    "--set experimental.train_augment_acc_noise_mps2=-0.1", "must not be negative")

    def test_motion_drive_windows_and_bad_specs(self):
        # A window of the configuration's own data ("@T0:T1") trains; a malformed or empty window is
        # refused naming the option and the drive as given.
        cli = os.environ["DKF_CLI"]
        with tempfile.TemporaryDirectory() as d:
            model = str(pathlib.Path(d) / "w.dkfm")
            ran(self, [cli, "motion", "train", "-c", str(KITTI_10HZ), "--train", "@0:200", "--val",
                       "@200:300", "--epochs", "1", "-o", model])
            self.assertTrue(pathlib.Path(model).exists())
            for spec, words in (("@abc", "T0:T1"), ("@10:5", "after its start"), ("@9000:9100", "fewer than 2")):
                bad = subprocess.run([cli, "motion", "train", "-c", str(KITTI_10HZ), "--train", spec, "--epochs", "1",
                                      "-o", model], capture_output=True, text=True)
                self.assertNotEqual(bad.returncode, 0, spec)
                self.assertIn("--train", bad.stderr, spec)
                self.assertIn(spec, bad.stderr)
                self.assertIn(words, bad.stderr, spec)

    def test_motion_targets_from_a_solution(self):
        # --train-target replaces a drive's targets by a solution of it (here the GNSS-aided EKF's);
        # one per --train drive, else refused naming the option; the trained model differs.
        cli = os.environ["DKF_CLI"]
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            ran(self, [cli, "ekf", "-c", str(KITTI_10HZ), "--nhc", "0", "--outages", "none", "--no-study",
                       "-o", str(d / "gnss")])
            sol = str(d / "gnss" / "solution.csv")
            base = [cli, "motion", "train", "-c", str(KITTI_10HZ), "--train", "@0:300", "--epochs", "1"]
            for name, extra in (("ref", []), ("sol", ["--train-target", sol])):
                ran(self, base + extra + ["-o", str(d / f"{name}.dkfm")])
            self.assertNotEqual((d / "ref.dkfm").read_bytes(), (d / "sol.dkfm").read_bytes())
            bad = subprocess.run(base + ["--train-target", sol, "--train-target", sol, "-o", str(d / "x.dkfm")],
                                 capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("--train-target", bad.stderr)
            self.assertIn("2 for 1", bad.stderr)

    def test_gil_released(self):
        # While one thread is inside run_ekf, a pure-Python thread keeps running. If the run held
        # the GIL, that thread would wait for it until the run returned, and no tick would fall in
        # the middle of the run (the switch interval is shortened so that the handover around the
        # call's start and end stays far from the middle).
        ticks = []
        stop = threading.Event()

        def ticker():
            while not stop.is_set():
                ticks.append(time.perf_counter())
                sum(range(50))  # some bytecode between ticks

        old_interval = sys.getswitchinterval()
        sys.setswitchinterval(1e-4)
        t = threading.Thread(target=ticker)
        t.start()
        try:
            t0 = time.perf_counter()
            first = dkf.run_ekf(self.ds, self.cfg, outages=[], study=True)
            t1 = time.perf_counter()
        finally:
            stop.set()
            t.join()
            sys.setswitchinterval(old_interval)
        span = t1 - t0
        self.assertGreater(span, 0.02, "the run is too short to tell")
        middle = [x for x in ticks if t0 + 0.25 * span < x < t1 - 0.25 * span]
        self.assertGreater(len(middle), 10,
                           f"{len(middle)} ticks of another thread in the middle {span / 2:.3f} s "
                           "of the run: it holds the GIL")
        # Two runs at once both get the full result.
        results = [None, None]

        def work(i):
            results[i] = dkf.run_ekf(self.ds, self.cfg, outages=[], study=False)

        threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        np.testing.assert_array_equal(results[0].lat_deg, results[1].lat_deg)
        self.assertEqual(len(first), len(results[0]))



class AllanTest(unittest.TestCase):
    """dkf allan on a user's own IMU log, described by a configuration's data.imu (docs/getting-started.md)."""

    @unittest.skipUnless(os.environ.get("DKF_CLI"), "DKF_CLI (the dkf program) not given")
    def test_a_jittered_logger_csv_gives_the_simulated_noise(self):
        cli = os.environ["DKF_CLI"]
        with tempfile.TemporaryDirectory() as tmp:
            tmp = pathlib.Path(tmp)
            (tmp / "static.yaml").write_text(
                "name: static\nseed: 3\nprofile:\n  name: static\n"
                "  start: {lat_deg: 49.0, lon_deg: 8.4, h_m: 115.0, yaw_deg: 0.0}\n"
                "  segments:\n    - stop: {dwell_s: 1800}\n"
                "imu:\n  rate_hz: 100\n  grade: consumer_mems\ngnss:\n  enabled: false\n")
            ran(self, [cli, "simulate", "-c", str(tmp / "static.yaml"), "-o", str(tmp / "sim")])
            sim = np.loadtxt(tmp / "sim" / "imu.csv", delimiter=",", comments="#", skiprows=2)
            self.assertEqual(sim.shape[1], 7)
            # The simulator writes increments (the first record only starts the clock): as rates.
            sim = sim[1:]
            sim[:, 1:] /= np.diff(np.r_[0.0, sim[:, 0]])[:, None]
            # A logger's layout: accel in g, gyro in deg/s, a millisecond tick that jitters by
            # +-2 ms around the 10 ms interval (the rtklibexplorer IMU's 8..11 ms).
            rng = np.random.default_rng(1)
            tick = np.round(sim[:, 0] * 1000.0) + rng.integers(-2, 3, len(sim))
            log = np.column_stack([sim[:, 4:7] / 9.80665, np.degrees(sim[:, 1:4]), tick])
            np.savetxt(tmp / "log.csv", log, delimiter=",", fmt=["%.9g"] * 6 + ["%d"])
            (tmp / "gnss.pos").write_text("% none\n")
            (tmp / "car.yaml").write_text(
                "data:\n  format: files\n  imu:\n    path: unused.csv\n    format: csv\n    csv:\n"
                "      columns: {accel: [0, 1, 2], gyro: [3, 4, 5], time: 6}\n"
                "      accel_unit: g\n      gyro_unit: dps\n      time_unit: ms\n"
                "  gnss: {path: gnss.pos, format: rtklib_pos}\n")
            r = ran(self, [cli, "allan", "-c", str(tmp / "car.yaml"), "-i", str(tmp / "log.csv")])
            self.assertIn("taken as equally spaced", r.stdout)
            line = [l for l in r.stdout.splitlines() if l.startswith("imu: {arw_deg_sqrt_h:")]
            self.assertEqual(len(line), 1, r.stdout)
            words = line[0].replace("{", " ").replace("}", " ").replace(",", " ").split()
            arw, vrw = float(words[2]), float(words[4])
            # consumer_mems: 0.6 deg/sqrt(h) and 0.15 m/s/sqrt(h) (src/sim/imu_errors.cpp); the
            # same record read as dkf's own imu.csv gives the same numbers.
            self.assertAlmostEqual(arw, 0.6, delta=0.05)
            self.assertAlmostEqual(vrw, 0.15, delta=0.015)
            direct = ran(self, [cli, "allan", "-i", str(tmp / "sim" / "imu.csv")])
            self.assertIn(line[0].split("#")[0], direct.stdout)
            # A gap is refused with its record; a configuration of another format is refused by name.
            np.savetxt(tmp / "gap.csv", np.delete(log, range(1000, 1100), axis=0), delimiter=",",
                       fmt=["%.9g"] * 6 + ["%d"])
            refused(self, [cli, "allan", "-c", str(tmp / "car.yaml"), "-i", str(tmp / "gap.csv")],
                    "gap.csv: record 1001 is", "without gaps")
            refused(self, [cli, "allan", "-c", str(KITTI_10HZ)], "data.format is kitti_oxts")

class BadInputTest(unittest.TestCase):
    def test_bad_yaml_names_file_and_key(self):
        with tempfile.TemporaryDirectory() as d:
            path = pathlib.Path(d) / "bad.yaml"
            path.write_text("filter:\n  no_such_key: 1\n")
            with self.assertRaises(ValueError) as c:
                dkf.load_config(path)
            self.assertIsInstance(c.exception, dkf.InputError)
            self.assertIn("bad.yaml", str(c.exception))
            self.assertIn("no_such_key", str(c.exception))

    def test_missing_data(self):
        with self.assertRaisesRegex(ValueError, "no_such_folder"):
            dkf.load_dataset("no_such_folder", format="kitti_oxts")
        with self.assertRaisesRegex(ValueError, "no such file"):
            dkf.load_model("no_such.model")

    @unittest.skipUnless(os.environ.get("DKF_CLI"), "DKF_CLI (the dkf program) not given")
    def test_gnss_gauss_markov_keys_checked(self):
        # One value or three (north,east,down); out of range refused naming the option and the key;
        # the old key says where it went.
        cli = os.environ["DKF_CLI"]
        for value, words in (("experimental.gnss_gm_sigma_m=[0.1,0.2]", "list of three"),
                             ("experimental.gnss_gm_sigma_m=-0.1", "must not be negative"),
                             ("experimental.gnss_gm_tau_s=0", "must be positive"),
                             ("filter.gnss_gm_tau_s=10", "moved to experimental.gnss_gm_tau_s")):
            bad = subprocess.run([cli, "ekf", "-c", str(KITTI_10HZ), "--no-study", "--set", value],
                                 capture_output=True, text=True)
            self.assertEqual(bad.returncode, 2, value)
            self.assertIn("--set " + value, bad.stderr, value)
            self.assertIn(words, bad.stderr, value)

    @unittest.skipUnless(os.environ.get("DKF_CLI"), "DKF_CLI (the dkf program) not given")
    def test_unaided_imu_noise_keys_checked(self):
        # Out of range refused naming the option and the key; the YAML keys are checked by the
        # config reader (tests/io/test_config.cpp), which the bindings share.
        cli = os.environ["DKF_CLI"]
        for value in ("experimental.unaided_after_s=-1", "experimental.unaided_after_s=4000",
                      "experimental.unaided_arw_deg_sqrt_h=0", "experimental.unaided_vrw_mps_sqrt_h=500"):
            bad = subprocess.run([cli, "ekf", "-c", str(KITTI_10HZ), "--no-study", "--set", value],
                                 capture_output=True, text=True)
            self.assertEqual(bad.returncode, 2, value)
            self.assertIn("--set " + value, bad.stderr, value)

    def test_arrays_validated(self):
        imu = np.zeros((10, 7))
        imu[:, 0] = np.arange(10) * 0.01
        imu[3, 5] = np.nan
        with self.assertRaises(ValueError) as c:
            dkf.Dataset.from_arrays(imu=imu)
        msg = str(c.exception)
        self.assertIn("imu", msg)
        self.assertIn("row 3", msg)
        self.assertIn("accel_y", msg)
        imu[3, 5] = 0.0
        with self.assertRaisesRegex(ValueError, r"gnss: expected an N x 4, 7 or 13 .*got shape \(5, 3\)"):
            dkf.Dataset.from_arrays(imu=imu, gnss=np.zeros((5, 3)))
        with self.assertRaisesRegex(ValueError, r"imu: expected an N x 7 array \(t_s, .*got shape \(7,\)"):
            dkf.Dataset.from_arrays(imu=imu[0])
        with self.assertRaisesRegex(ValueError, "reference: row 1: time"):
            dkf.Dataset.from_arrays(imu=imu, reference=np.zeros((2, 10)))
        with self.assertRaisesRegex(ValueError, "lat_deg 95"):
            dkf.Dataset.from_arrays(imu=imu, gnss=[[0.0, 95.0, 8.0, 100.0]])
        with self.assertRaisesRegex(ValueError, "kind"):
            dkf.Dataset.from_arrays(imu=imu, kind="delta")
        ds = dkf.Dataset.from_arrays(imu=imu)
        with self.assertRaisesRegex(ValueError, "no reference"):
            dkf.run_ekf(ds)
        with self.assertRaisesRegex(ValueError, "outages: entry 0"):
            dkf.run_ekf(ds, outages=[(10.0, -1.0)])


class StaticArraysTest(unittest.TestCase):
    """A resting, level IMU facing north with a fixed GNSS antenna: the solution must stay put."""

    def make(self, duration_s=120.0, rate_hz=100.0):
        lat_deg, lon_deg, h_m = 48.0, 11.0, 500.0
        lat = math.radians(lat_deg)
        earth_rate_radps = 7.292115e-5
        n = int(duration_s * rate_hz) + 1
        t = np.arange(n) / rate_hz
        imu = np.zeros((n, 7))
        imu[:, 0] = t
        # Body = NED (level, yaw 0): the gyro sees the earth's rotation, the accelerometer -g on z
        # (gravity corrected for the height with the free-air gradient).
        imu[:, 1] = earth_rate_radps * math.cos(lat)
        imu[:, 3] = -earth_rate_radps * math.sin(lat)
        imu[:, 6] = -(normal_gravity_mps2(lat) - 3.086e-6 * h_m)
        tg = np.arange(0.0, duration_s + 1e-9, 1.0)
        gnss = np.column_stack([tg, np.full_like(tg, lat_deg), np.full_like(tg, lon_deg), np.full_like(tg, h_m),
                                np.full((tg.size, 3), 0.5)])
        tr = np.arange(0.0, duration_s + 1e-9, 0.1)
        reference = np.zeros((tr.size, 10))
        reference[:, :4] = np.column_stack([tr, np.full_like(tr, lat_deg), np.full_like(tr, lon_deg),
                                            np.full_like(tr, h_m)])
        return dkf.Dataset.from_arrays(imu=imu, gnss=gnss, reference=reference, kind="rate", name="static")

    def test_stays_put(self):
        ds = self.make()
        self.assertEqual(ds.name, "static")
        r = dkf.run_ekf(ds, dkf.RunConfig(), study=False)
        self.assertEqual(len(r), ds.imu.shape[0])
        self.assertTrue(r.error_valid.all())
        # The inputs are exact, so the mechanization alone keeps it at rest (to well under a
        # centimetre); a wrong gravity or earth-rate model or frame convention would not.
        self.assertLess(np.abs(r.pos_error_ned_m).max(), 0.05)
        self.assertLess(np.abs(r.v_ned_mps).max(), 0.01)
        self.assertLess(np.abs(r.rpy_deg[:, :2]).max(), 0.01)

    def test_outage_without_motion(self):
        # 20 s without GNSS at rest, on exact inputs: no drift to speak of.
        r = dkf.run_ekf(self.make(), dkf.RunConfig(), outages=[(60.0, 20.0)], study=False)
        self.assertLess(r.outages[0]["horiz_end_m"], 0.1)
        self.assertGreater(int(r.in_outage.sum()), 0)


class DeepTest(unittest.TestCase):
    def test_train_save_load_run(self):
        with tempfile.TemporaryDirectory() as d:
            cfg_path = pathlib.Path(d) / "tiny.yaml"
            cfg_path.write_text(f"""
data: {{format: kitti_oxts, path: "{KITTI_DATA}", gnss_sigma_m: [0.05, 0.05, 0.1]}}
filter: {{gnss_velocity: false, drop_interpolated_imu: true, innovation_gate_chi2: 0}}  # as config/experiments/: measured without the gate
deep:
  preset: fast
  variants:
    - {{name: tiny, hidden: [8], epochs: 3, patience: 0}}
    - {{name: tiny_smoothed, hidden: [8], epochs: 2, patience: 0, targets_from: smoother}}
""")
            cfg = dkf.load_config(cfg_path)
            self.assertEqual(cfg.variants, ["tiny", "tiny_smoothed"])
            ds = dkf.load_dataset(cfg)
            epochs = []
            tr = dkf.train(cfg, ds, until_s=250.0, progress=epochs.append)
            self.assertEqual([e["epoch"] for e in epochs], [0, 1, 2])
            self.assertEqual(tr.history["train_loss"].shape, (3,))
            self.assertTrue(np.all(np.isfinite(tr.history["train_loss"])))
            self.assertGreater(tr.train_windows, 100)
            self.assertEqual(tr.model.hidden_sizes, [8])
            self.assertIn("250.0", tr.model.metadata["training_data"])

            path = pathlib.Path(d) / "tiny.model"
            tr.model.save(path)
            model = dkf.load_model(path)
            self.assertEqual(model.sequence_length, tr.model.sequence_length)
            self.assertEqual(model.metadata, tr.model.metadata)

            outage = [(300.0, 30.0)]
            deep = dkf.run_deep(ds, cfg, model, outages=outage, study=False)
            again = dkf.run_deep(ds, cfg, str(path), outages=outage, study=False)
            self.assertEqual(deep.filter_name, "deep EKF")
            self.assertGreater(int(deep.model_prior.sum()), 0)
            self.assertTrue(np.all(np.isfinite(deep.lat_deg)))
            self.assertLess(deep.rmse_horiz_with_gnss_m, 2.0)
            self.assertTrue(0.0 < deep.outages[0]["horiz_end_m"] < 200.0)
            np.testing.assert_array_equal(deep.lat_deg, again.lat_deg)

            # The same training as `dkf train`: the model files are identical, byte for byte (for
            # the smoother's targets too).
            smoothed = dkf.train(cfg, ds, variant="tiny_smoothed", until_s=250.0)
            self.assertIn("smoother", smoothed.model.metadata["training_data"])
            smoothed.model.save(pathlib.Path(d) / "tiny_smoothed.model")
            if os.environ.get("DKF_CLI"):
                for variant in cfg.variants:
                    cli_model = pathlib.Path(d) / f"cli_{variant}.model"
                    subprocess.run([os.environ["DKF_CLI"], "train", "-c", str(cfg_path), "-m", str(cli_model),
                                    "--variant", variant, "--until", "250", "-q"], check=True, capture_output=True)
                    self.assertEqual(cli_model.read_bytes(), (pathlib.Path(d) / f"{variant}.model").read_bytes(),
                                     variant)

            # An exception in the progress callback stops the training and reaches the caller.
            def stop(_):
                raise KeyboardInterrupt

            with self.assertRaises(KeyboardInterrupt):
                dkf.train(cfg, ds, progress=stop)
            with self.assertRaisesRegex(ValueError, "variant 'nope'"):
                dkf.train(cfg, ds, variant="nope")


class SimulateTest(unittest.TestCase):
    def test_simulate_and_filter(self):
        ds, hidden = dkf.simulate(ROOT / "config" / "sim" / "hidden_variable_test.yaml", duration_s=30.0,
                                  seed=3, hidden=True)
        self.assertEqual(ds.imu_kind, "increment")
        self.assertEqual(hidden.shape, (ds.imu.shape[0], 8))
        self.assertAlmostEqual(ds.duration_s, 30.0, delta=0.02)
        r = dkf.run_ekf(ds, study=False)
        self.assertTrue(np.all(np.isfinite(r.pos_error_ned_m[r.error_valid])))
        self.assertLess(horizontal_rms(r), 2.0)


if __name__ == "__main__":
    unittest.main()
