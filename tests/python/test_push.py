"""Tests of the push API dkf.Filter (docs/python.md, "Push API") and of the model-file arrays.

Run by CTest (tests/python/CMakeLists.txt) as /usr/bin/python3 -m unittest test_push, with the build's
module folder on PYTHONPATH, DKF_CLI the dkf program, and the source tree as the working directory.
"""
import copy
import csv
import os
import pathlib
import re
import subprocess
import tempfile
import unittest

import numpy as np

import dkf

ROOT = pathlib.Path(os.environ.get("DKF_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SIM_CONFIG = ROOT / "config" / "sim" / "hidden_variable_test.yaml"
EKF_CONFIG = ROOT / "config" / "sim" / "ekf" / "hidden_variable_drive1.yaml"
KITTI_10HZ = ROOT / "config" / "kitti_0034_10hz.yaml"
KITTI_100HZ = ROOT / "config" / "kitti_0034_100hz.yaml"
MEMS_NHC = ROOT / "config" / "mems_0708_nhc.yaml"
# The mounting and clock offset dkf ekf estimates on the MEMS drive (its summary's data notes).
MEMS_GIVEN = ["align.mounting=given", "align.mounting_rpy_deg=[-179.48,6.43,-174.35]",
              "align.imu_time_offset_s=-0.120"]
# The per-epoch arrays a push run and run_ekf both give, compared element by element.
COMPARED = ("t_s", "lat_deg", "lon_deg", "h_m", "v_ned_mps", "rpy_deg", "bias_acc_mps2", "bias_gyro_radps",
            "sigma", "nis", "gnss_due", "gnss_used", "gnss_rejected", "in_outage")


def setUpModule():
    os.chdir(ROOT)


def simulated(seconds, seed, output="increments", tmp=None):
    """A simulated drive; output "rates" needs tmp, a folder for the edited configuration."""
    if output == "increments":
        return dkf.simulate(SIM_CONFIG, seed=seed, duration_s=seconds)
    text = SIM_CONFIG.read_text()
    text = text.replace("profile: ../profiles/", f"profile: {SIM_CONFIG.parent.parent}/profiles/")
    text = text.replace("output: increments", "output: rates")
    path = pathlib.Path(tmp) / "sim_rates.yaml"
    path.write_text(text)
    return dkf.simulate(path, seed=seed, duration_s=seconds)


def push_one_by_one(f, imu, gnss, kind="increment", delay_s=0.0):
    """Feeds the records one by one as a live loop would: the fixes taken by each IMU record's time
    first (the batch runner's rule; with delay_s, each fix only once the records up to its time +
    delay_s are in), then the record, and finish() at the end. Returns the epochs and, per fix fed,
    the index of the first epoch closed after it."""
    feed = f.feed_imu if kind == "rate" else f.feed_imu_increment
    epochs, j, arrivals = [], 0, []
    for row in imu:
        while j < len(gnss) and gnss[j, 0] + delay_s <= row[0] + 1e-9:
            g = gnss[j]
            f.feed_gnss(g[0], g[1], g[2], g[3], g[4:7])
            arrivals.append(len(epochs))
            j += 1
        epochs.extend(feed(row[0], row[1:4], row[4:7]))
    epochs.extend(f.finish())
    return epochs, arrivals


def same_records(sim, kind):
    """The data set the batch run is given, built from the arrays the push API is fed (Dataset.imu,
    .gnss, .reference), so that both convert the same degrees to radians: the simulator's own fixes
    are in radians, and degrees and back are off by up to an ulp."""
    return dkf.Dataset.from_arrays(imu=sim.imu, gnss=sim.gnss, reference=sim.reference, kind=kind)


class PushMatchesBatchTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cfg = dkf.load_config(EKF_CONFIG)
        cls.sim = simulated(120.0, seed=11)
        cls.imu, cls.gnss = cls.sim.imu, cls.sim.gnss
        cls.ds = same_records(cls.sim, "increment")

    def assert_same_as_batch(self, pushed, batch):
        for name in COMPARED:
            np.testing.assert_array_equal(pushed[name], getattr(batch, name), err_msg=name)

    def test_array_feed_equals_run_ekf_exactly(self):
        # The same records, the same filter: the batch run is this loop, so the numbers are equal to
        # the last bit (no tolerance), also with an outage.
        for outages in ([], [(40.0, 20.0)]):
            batch = dkf.run_ekf(self.ds, self.cfg, outages=outages, study=False)
            f = dkf.Filter.from_dataset(self.ds, self.cfg, outages=outages)
            pushed = f.feed_imu_array(self.imu, self.gnss, kind="increment", finish=True)
            self.assert_same_as_batch(pushed, batch)
            self.assertEqual(f.stats["epochs"], len(batch))
            self.assertEqual(f.stats["gnss_used"], batch.stats["gnss_used"])
            self.assertEqual(f.stats["gnss_hidden"], batch.stats["gnss_hidden"])
            self.assertEqual(bool(outages), bool(pushed["in_outage"].any()))

    def test_simulated_data_set_itself(self):
        # run_ekf on the simulator's data set (fixes in radians) against the push of its arrays (in
        # degrees): apart by the rounding of degrees to radians, far below a millimetre.
        batch = dkf.run_ekf(self.sim, self.cfg, study=False)
        pushed = dkf.Filter.from_dataset(self.sim, self.cfg).feed_imu_array(self.imu, self.gnss, kind="increment",
                                                                            finish=True)
        np.testing.assert_allclose(pushed["lat_deg"], batch.lat_deg, rtol=0, atol=1e-12)  # 1e-7 mm
        np.testing.assert_allclose(pushed["h_m"], batch.h_m, rtol=0, atol=1e-8)
        np.testing.assert_allclose(pushed["v_ned_mps"], batch.v_ned_mps, rtol=0, atol=1e-7)
        np.testing.assert_array_equal(pushed["gnss_used"], batch.gnss_used)

    def test_one_by_one_equals_run_ekf(self):
        f = dkf.Filter.from_dataset(self.ds, self.cfg)
        epochs, _ = push_one_by_one(f, self.imu, self.gnss)
        batch = dkf.run_ekf(self.ds, self.cfg, study=False)
        self.assertEqual(len(epochs), len(batch))
        np.testing.assert_array_equal([e.lat_deg for e in epochs], batch.lat_deg)
        np.testing.assert_array_equal(np.array([e.v_ned_mps for e in epochs]), batch.v_ned_mps)
        np.testing.assert_array_equal(np.array([e.sigma for e in epochs]), batch.sigma)
        np.testing.assert_array_equal([e.nis for e in epochs], batch.nis)
        np.testing.assert_array_equal([e.gnss_used for e in epochs], batch.gnss_used)
        used = [e for e in epochs if e.gnss_used]
        self.assertTrue(used)
        self.assertTrue(all(np.all(e.gnss_innovation_sigma_m > 0) for e in used))
        self.assertTrue(all(np.all(e.gnss_innovation_m == 0) for e in epochs if not e.gnss_due))
        self.assertEqual(f.last.index, len(epochs) - 1)
        self.assertEqual(f.last_imu_t_s, self.imu[-1, 0])

    def test_chunks_equal_one_call(self):
        # Records fed in chunks (a live system's batches): a fix after a chunk's last record waits
        # for the next one, so the run is the same as in one call.
        whole = dkf.Filter.from_dataset(self.ds, self.cfg).feed_imu_array(self.imu, self.gnss, kind="increment",
                                                                          finish=True)
        f = dkf.Filter.from_dataset(self.ds, self.cfg)
        imu, gnss = self.imu, self.gnss
        parts = []
        for a, b in ((0, 3001), (3001, 3002), (3002, len(imu))):
            t_end = imu[b, 0] if b < len(imu) else np.inf
            g = gnss[(gnss[:, 0] >= (imu[a, 0] if a else -np.inf)) & (gnss[:, 0] < t_end)]
            parts.append(f.feed_imu_array(imu[a:b], g, kind="increment", finish=b == len(imu)))
        for name in COMPARED:
            np.testing.assert_array_equal(np.concatenate([p[name] for p in parts]), whole[name], err_msg=name)

    def test_given_initial_state(self):
        # Started by hand from the reference's first row (the truth at the first IMU record): the
        # state from_dataset takes, converted from degrees as Dataset.from_arrays converts it.
        ref = self.sim.reference
        self.assertEqual(ref[0, 0], self.imu[0, 0])
        f = dkf.Filter(self.cfg, lat_deg=ref[0, 1], lon_deg=ref[0, 2], h_m=ref[0, 3], v_ned_mps=ref[0, 4:7],
                       rpy_deg=ref[0, 7:10])
        pushed = f.feed_imu_array(self.imu, self.gnss, kind="increment", finish=True)
        self.assert_same_as_batch(pushed, dkf.run_ekf(self.ds, self.cfg, study=False))

    def test_rates(self):
        with tempfile.TemporaryDirectory() as tmp:
            sim = simulated(40.0, seed=5, output="rates", tmp=tmp)
        self.assertEqual(sim.imu_kind, "rate")
        batch = dkf.run_ekf(same_records(sim, "rate"), self.cfg, study=False)
        epochs, _ = push_one_by_one(dkf.Filter.from_dataset(same_records(sim, "rate"), self.cfg), sim.imu,
                                    sim.gnss, kind="rate")
        np.testing.assert_array_equal([e.lon_deg for e in epochs], batch.lon_deg)
        np.testing.assert_array_equal(np.array([e.rpy_deg for e in epochs]), batch.rpy_deg)


class PushKittiTest(unittest.TestCase):
    def test_screened_records_equal_run_ekf(self):
        # Real data needs the batch run's screening: KITTI's sync folders fill dropouts with
        # interpolated frames, which run_ekf drops (drop_interpolated_imu). The push API's preparation
        # stage is the batch run's: the records as loaded, pushed, give run_ekf's run bit for bit, also
        # through the configured outages and with the fixes' velocities, and its screening report.
        cfg = dkf.load_config(KITTI_10HZ)
        loaded = dkf.load_dataset(cfg)
        ds = dkf.Dataset.from_arrays(imu=loaded.imu, gnss=loaded.gnss, reference=loaded.reference, kind="rate")
        batch = dkf.run_ekf(ds, cfg, study=False)
        f = dkf.Filter.from_dataset(ds, cfg)
        pushed = f.feed_imu_array(loaded.imu, loaded.gnss, kind="rate", finish=True)
        for name in COMPARED:
            np.testing.assert_array_equal(pushed[name], getattr(batch, name), err_msg=name)
        self.assertTrue(pushed["in_outage"].any())
        report = f.time_report
        self.assertEqual(report, {k: batch.stats["imu_screening"][k] for k in report})
        self.assertGreater(report["synthetic"], 0)
        self.assertEqual(report, dkf.screen_imu(loaded.imu, cfg)[1])
        self.assertLess(len(batch), len(loaded.imu))
        # One by one, with the fixes' velocities given to feed_gnss: the same run.
        f = dkf.Filter.from_dataset(ds, cfg)
        gnss, j, lat = loaded.gnss, 0, []
        for row in loaded.imu:
            while j < len(gnss) and gnss[j, 0] <= row[0] + 1e-9:
                g = gnss[j]
                f.feed_gnss(g[0], g[1], g[2], g[3], g[4:7], v_ned_mps=g[7:10], sigma_v_ned_mps=g[10:13])
                j += 1
            lat += [e.lat_deg for e in f.feed_imu(row[0], row[1:4], row[4:7])]
        lat += [e.lat_deg for e in f.finish()]
        np.testing.assert_array_equal(lat, batch.lat_deg)


class PipelineParityTest(unittest.TestCase):
    """What dkf stream gets (pipeline::LiveRun), through Python: the same solution as run_ekf."""

    def test_kitti_100hz_with_a_gyro_lag_equals_run_ekf(self):
        # KITTI 2011_10_03_drive_0034 at 100 Hz with a gyro lag set in the configuration (the 55 ms
        # 'dkf lag' measured; the file keeps 0): pushed, the records go through the same preparation
        # (screening, gyro re-timing) as in run_ekf, to the bit. The data set is rebuilt from its
        # arrays so that both runs convert the same degrees to radians.
        cfg = dkf.load_config(KITTI_100HZ, set=["imu.gyro_lag_s=0.055"])
        loaded = dkf.load_dataset(cfg)
        ds = dkf.Dataset.from_arrays(imu=loaded.imu, gnss=loaded.gnss, reference=loaded.reference, kind="rate")
        batch = dkf.run_ekf(ds, cfg, outages=[], study=False)
        f = dkf.Filter.from_dataset(ds, cfg, outages=[])
        pushed = f.feed_imu_array(ds.imu, ds.gnss, finish=True)
        self.assertGreater(len(batch), 47000)
        for name in COMPARED:
            np.testing.assert_array_equal(pushed[name], getattr(batch, name), err_msg=name)
        self.assertEqual(f.stats["gnss_used"], batch.stats["gnss_used"])
        # The lag is applied, not ignored: without it the solution is another.
        no_lag = dkf.Filter.from_dataset(ds, dkf.load_config(KITTI_100HZ), outages=[])
        self.assertFalse(np.array_equal(no_lag.feed_imu_array(ds.imu, ds.gnss, finish=True)["rpy_deg"],
                                        pushed["rpy_deg"]))

    def test_mems_drive_aligned_by_the_push_api(self):
        # The MEMS drive with the mounting and clock offset dkf ekf estimates given (its summary's
        # data notes): the records as read (dkf.read_dataset), pushed into a filter with no initial
        # state, are rotated, re-timed and aligned on the GNSS track by the filter itself; the run
        # starts at run_ekf's first epoch and follows it. Not to the bit: run_ekf's fixes are the
        # file's radians, the pushed ones Dataset.gnss's degrees; the difference is the rounding of
        # that conversion, micrometres.
        cfg = dkf.load_config(MEMS_NHC, set=MEMS_GIVEN)
        batch = dkf.run_ekf(dkf.load_dataset(cfg), cfg, outages=[], study=False)
        raw = dkf.read_dataset(cfg)
        f = dkf.Filter(cfg, outages=[])
        self.assertFalse(f.started)
        head = f.feed_imu_array(raw.imu[:100], raw.gnss[raw.gnss[:, 0] < raw.imu[100, 0]])
        self.assertFalse(f.started)
        self.assertEqual(len(head["t_s"]), 0)
        rest = f.feed_imu_array(raw.imu[100:], raw.gnss[raw.gnss[:, 0] >= raw.imu[100, 0]], finish=True)
        self.assertTrue(f.started)
        self.assertIn("aligned on the GNSS track at t = 38.76 s", f.start_note)
        self.assertEqual(rest["t_s"][0], batch.t_s[0])  # the same first epoch
        np.testing.assert_array_equal(rest["t_s"], batch.t_s)
        np.testing.assert_array_equal(rest["gnss_used"], batch.gnss_used)
        north_m = np.radians(rest["lat_deg"] - batch.lat_deg) * 6.4e6
        east_m = np.radians(rest["lon_deg"] - batch.lon_deg) * 6.4e6 * np.cos(np.radians(batch.lat_deg))
        self.assertLess(np.max(np.abs(north_m)), 1e-6)
        self.assertLess(np.max(np.abs(east_m)), 1e-6)
        self.assertLess(np.max(np.abs(rest["h_m"] - batch.h_m)), 1e-6)
        self.assertEqual(f.stats["gnss_stale"], batch.stats["gnss_stale"])


class LateFixTest(unittest.TestCase):
    def test_late_fixes_are_applied_at_their_time(self):
        # Every fix pushed 0.05 s late (after the IMU records up to its time + 0.05 s): the epoch
        # closed right after it arrives is the on-time run's epoch, to the bit (the filter re-ran from
        # a copy kept before the fix); the epochs handed out before it arrived are not revised.
        cfg = dkf.load_config(EKF_CONFIG)
        sim = simulated(60.0, seed=4)
        ds = same_records(sim, "increment")
        on_time, _ = push_one_by_one(dkf.Filter.from_dataset(ds, cfg), sim.imu, sim.gnss)
        f = dkf.Filter.from_dataset(ds, cfg)
        self.assertEqual(f.fix_history_s, 1.0)
        late, arrivals = push_one_by_one(f, sim.imu, sim.gnss, delay_s=0.05)
        self.assertEqual(len(late), len(on_time))
        self.assertGreater(len(arrivals), 50)
        self.assertEqual(f.late_applied, len(arrivals))
        self.assertEqual(f.late_dropped, 0)
        for k in arrivals:
            a, b = on_time[k], late[k]
            self.assertEqual((a.t_s, a.lat_deg, a.lon_deg, a.h_m), (b.t_s, b.lat_deg, b.lon_deg, b.h_m), k)
            np.testing.assert_array_equal(a.v_ned_mps, b.v_ned_mps)
            np.testing.assert_array_equal(a.sigma, b.sigma)
        # The epoch before each arrival went out without the fix.
        self.assertTrue(all(on_time[k - 1].lat_deg != late[k - 1].lat_deg for k in arrivals if k > 0))
        # Without the history every late fix is stale: none is used.
        g = dkf.Filter.from_dataset(ds, cfg, fix_history_s=0.0)
        push_one_by_one(g, sim.imu, sim.gnss, delay_s=0.05)
        self.assertEqual(g.stats["gnss_used"], 0)
        self.assertEqual(g.stats["gnss_stale"], len(arrivals))
        # Later than the history keeps copies for (at least fix_history_s, at most that plus the
        # 0.1 s between copies): counted and not used.
        h = dkf.Filter.from_dataset(ds, cfg, fix_history_s=0.2)
        push_one_by_one(h, sim.imu, sim.gnss, delay_s=0.5)
        self.assertEqual(h.late_dropped, len(arrivals))
        self.assertEqual(h.stats["gnss_used"], 0)


class PushAlignedTest(unittest.TestCase):
    def test_aligned_data_set(self):
        # A data set aligned on its GNSS track (config/mems_0708.yaml: mounting, time offset, start
        # state from the track, all estimated by load_dataset): from_dataset starts at the alignment,
        # records before it are refused naming it, and the records from it on give run_ekf's solution
        # to the rounding of the fixes' degrees (Dataset.gnss) to radians.
        cfg = dkf.load_config(ROOT / "config" / "mems_0708.yaml")
        ds = dkf.load_dataset(cfg)
        batch = dkf.run_ekf(ds, cfg, study=False)
        f = dkf.Filter.from_dataset(ds, cfg)
        self.assertGreater(f.start_t_s, ds.imu[0, 0])
        with self.assertRaisesRegex(dkf.InputError, "before the data set's alignment at"):
            f.feed_imu_array(ds.imu, ds.gnss)
        pushed = f.feed_imu_array(ds.imu[ds.imu[:, 0] >= f.start_t_s - 1e-9], ds.gnss, finish=True)
        np.testing.assert_array_equal(pushed["t_s"], batch.t_s)
        np.testing.assert_array_equal(pushed["gnss_used"], batch.gnss_used)
        north_m = np.radians(pushed["lat_deg"] - batch.lat_deg) * 6.4e6
        self.assertLess(np.max(np.abs(north_m)), 1e-6)
        self.assertLess(np.max(np.abs(pushed["h_m"] - batch.h_m)), 1e-6)
        self.assertEqual(f.stats["gnss_stale"], batch.stats["gnss_stale"])


class PushMotionModelTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.model = os.path.join(cls.tmp.name, "small.dkfm")
        # One epoch on the first 200 s of the 10 Hz drive: plumbing, not accuracy.
        subprocess.run([os.environ["DKF_CLI"], "motion", "train", "-c", str(KITTI_10HZ), "--train", "@0:200",
                        "--epochs", "1", "-o", cls.model], check=True, capture_output=True)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_learned_measurements_equal_run_ekf(self):
        cfg = dkf.load_config(KITTI_10HZ)
        loaded = dkf.load_dataset(cfg)
        ds = dkf.Dataset.from_arrays(imu=loaded.imu, gnss=loaded.gnss, reference=loaded.reference, kind="rate")
        batch = dkf.run_ekf(ds, cfg, outages=[(100.0, 60.0)], study=False, motion_model=self.model)
        f = dkf.Filter.from_dataset(ds, cfg, outages=[(100.0, 60.0)], motion_model=self.model)
        pushed = f.feed_imu_array(loaded.imu, loaded.gnss, kind="rate", finish=True)
        for name in COMPARED:
            np.testing.assert_array_equal(pushed[name], getattr(batch, name), err_msg=name)
        self.assertEqual(f.stats["motion_updates"], batch.stats["motion_updates"])
        self.assertGreater(f.stats["motion_updates"], 0)
        plain = dkf.Filter.from_dataset(ds, cfg, outages=[(100.0, 60.0)]).feed_imu_array(loaded.imu, loaded.gnss,
                                                                                          finish=True)
        self.assertFalse(np.array_equal(plain["lat_deg"], pushed["lat_deg"]))

    def test_model_of_another_rate_is_refused(self):
        # The 10 Hz model on 100 Hz records: refused once 50 intervals show the rate, naming the file;
        # an array is refused before any of it is fed.
        f = dkf.Filter(lat_deg=49.0, lon_deg=8.4, h_m=110.0, motion_model=self.model)
        imu = np.zeros((80, 7))
        imu[:, 0] = np.arange(80) * 0.01
        imu[:, 6] = -9.81
        with self.assertRaises(dkf.InputError) as cm:
            f.feed_imu_array(imu)
        self.assertIn("small.dkfm", str(cm.exception))
        self.assertIn("but the IMU input is 100 Hz", str(cm.exception))
        self.assertIsNone(f.last_imu_t_s)
        for row in imu[:50]:
            f.feed_imu(row[0], row[1:4], row[4:7])
        with self.assertRaisesRegex(dkf.InputError, "small.dkfm"):
            f.feed_imu(imu[50, 0], imu[50, 1:4], imu[50, 4:7])
        self.assertEqual(f.last_imu_t_s, imu[49, 0])
        with self.assertRaisesRegex(dkf.InputError, "small.dkfm"):
            dkf.Filter.from_dataset(simulated(5.0, seed=1), motion_model=self.model)
        with self.assertRaisesRegex(dkf.InputError, "nope.dkfm"):
            dkf.Filter(lat_deg=49.0, lon_deg=8.4, h_m=110.0, motion_model=os.path.join(self.tmp.name, "nope.dkfm"))


class PushMatchesCliTest(unittest.TestCase):
    def test_same_solution_as_dkf_ekf(self):
        # The drive written by `dkf simulate`, filtered by `dkf ekf --outages none`, and the same
        # files read by the module and pushed: solution.csv's columns agree to their printed digits.
        cli = os.environ["DKF_CLI"]
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            subprocess.run([cli, "simulate", "-c", str(SIM_CONFIG), "--seed", "7", "--duration", "60", "-o",
                            str(d / "sim")], check=True, capture_output=True)
            subprocess.run([cli, "ekf", "-c", str(EKF_CONFIG), "--data", str(d / "sim"), "--outages", "none",
                            "--no-study", "-o", str(d / "out")], check=True, capture_output=True)
            with open(d / "out" / "solution.csv") as fh:
                rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
            cfg = dkf.load_config(EKF_CONFIG)
            cfg.data_path = str(d / "sim")
            ds = dkf.load_dataset(cfg)  # the records `dkf ekf` read
        pushed = dkf.Filter.from_dataset(ds, cfg, outages=[]).feed_imu_array(ds.imu, ds.gnss, kind=ds.imu_kind,
                                                                              finish=True)
        self.assertEqual(len(rows), len(pushed["t_s"]))
        # solution.csv's digits (io/results/results_rows.cpp): fixed decimals, sigmas 4 significant.
        for col, values, decimals in (("time_s", pushed["t_s"], 6), ("lat_deg", pushed["lat_deg"], 10),
                                      ("lon_deg", pushed["lon_deg"], 10), ("h_m", pushed["h_m"], 4),
                                      ("vn_mps", pushed["v_ned_mps"][:, 0], 4),
                                      ("yaw_deg", pushed["rpy_deg"][:, 2], 5),
                                      ("sigma_n_m", pushed["sigma"][:, 0], None)):
            printed = np.array([float(r[col]) for r in rows])
            if decimals is None:
                half_digit = 0.5 * 10.0 ** (np.floor(np.log10(np.abs(values))) - 3)
            else:
                half_digit = 0.5 * 10.0 ** -decimals
            worst = np.max(np.abs(printed - values) - half_digit * (1 + 1e-9))
            self.assertLessEqual(worst, 0.0, col)


class CopyTest(unittest.TestCase):
    def test_copy_is_an_independent_branch(self):
        cfg = dkf.load_config(EKF_CONFIG)
        ds = simulated(60.0, seed=2)
        imu, gnss = ds.imu, ds.gnss
        half = len(imu) // 2
        t_half = imu[half, 0]
        early = gnss[gnss[:, 0] < t_half]
        late = gnss[gnss[:, 0] >= t_half]
        straight = dkf.Filter.from_dataset(ds, cfg).feed_imu_array(imu, gnss, kind="increment", finish=True)

        f = dkf.Filter.from_dataset(ds, cfg)
        first = len(f.feed_imu_array(imu[:half], early, kind="increment")["t_s"])
        for branch in (copy.copy(f), copy.deepcopy(f), f.copy()):
            # The branch runs without GNSS (dead reckoning); the original is not affected by it.
            dr = branch.feed_imu_array(imu[half:], None, kind="increment", finish=True)
            self.assertFalse(dr["gnss_used"].any())
            self.assertGreater(dr["sigma"][-1, 0], straight["sigma"][-1, 0])
            self.assertEqual(f.last_imu_t_s, imu[half - 1, 0])
            self.assertTrue(branch.started)
        rest = f.feed_imu_array(imu[half:], late, kind="increment", finish=True)
        np.testing.assert_array_equal(rest["lat_deg"], straight["lat_deg"][first:])
        np.testing.assert_array_equal(rest["sigma"], straight["sigma"][first:])
        # And a branch fed the same records continues exactly as the original did.
        g = dkf.Filter.from_dataset(ds, cfg)
        g.feed_imu_array(imu[:half], early, kind="increment")
        twin = copy.copy(g).feed_imu_array(imu[half:], late, kind="increment", finish=True)
        np.testing.assert_array_equal(twin["h_m"], straight["h_m"][first:])

    def test_copy_before_the_start_aligns_on_its_own(self):
        # A filter still waiting for the alignment, copied: both align and run the same.
        cfg = dkf.load_config(MEMS_NHC, set=MEMS_GIVEN)
        raw = dkf.read_dataset(cfg)
        f = dkf.Filter(cfg, outages=[])
        n = 1000
        f.feed_imu_array(raw.imu[:n], raw.gnss[raw.gnss[:, 0] < raw.imu[n, 0]])
        self.assertFalse(f.started)
        twin = copy.copy(f)
        rest_gnss = raw.gnss[raw.gnss[:, 0] >= raw.imu[n, 0]]
        a = f.feed_imu_array(raw.imu[n:8000], rest_gnss, finish=True)
        b = twin.feed_imu_array(raw.imu[n:8000], rest_gnss, finish=True)
        self.assertTrue(f.started and twin.started)
        self.assertGreater(len(a["t_s"]), 1000)
        np.testing.assert_array_equal(a["lat_deg"], b["lat_deg"])


class BadInputTest(unittest.TestCase):
    def setUp(self):
        self.f = dkf.Filter(lat_deg=49.0, lon_deg=8.4, h_m=110.0)
        self.f.feed_imu(0.0, [0, 0, 0], [0, 0, -9.81])
        self.f.feed_imu(0.01, [0, 0, 0], [0, 0, -9.81])

    def refused(self, fragments, fn, *args, **kw):
        with self.assertRaises(dkf.InputError) as cm:
            fn(*args, **kw)
        for frag in fragments:
            self.assertIn(frag, str(cm.exception))
        self.assertTrue(issubclass(dkf.InputError, ValueError))

    def test_imu(self):
        f = self.f
        self.refused(["Filter.feed_imu", "gyro_radps", "expected 3 values", "(2,)"], f.feed_imu, 0.02, [0, 0],
                     [0, 0, -9.81])
        self.refused(["accel_mps2[1]", "not finite", "nan"], f.feed_imu, 0.02, [0, 0, 0], [0, np.nan, -9.81])
        self.refused(["t_s", "not finite"], f.feed_imu, np.inf, [0, 0, 0], [0, 0, -9.81])
        self.refused(["feed_imu_increment", "dv_mps", "(3, 1)"], f.feed_imu_increment, 0.02, [0, 0, 0],
                     [[0], [0], [0]])
        self.assertEqual(f.last_imu_t_s, 0.01)  # nothing refused was fed
        f.feed_imu(0.02, [0, 0, 0], [0, 0, -9.81])
        self.refused(["feed_imu_increment", "fed rate records so far", "one kind"], f.feed_imu_increment, 0.03,
                     [0, 0, 0], [0, 0, -0.0981])
        self.refused(["feed_imu_array", "fed rate records so far"], f.feed_imu_array,
                     np.array([[0.03, 0, 0, 0, 0, 0, -0.0981]]), kind="increment")
        self.assertEqual(f.last_imu_t_s, 0.02)
        # A backward or repeated time tag is not refused: the preparation drops it, as run_ekf's and
        # dkf stream's do, and counts it.
        self.assertEqual(f.feed_imu(0.005, [0, 0, 0], [0, 0, -9.81]), [])
        self.assertEqual(f.feed_imu(0.02, [0, 0, 0], [0, 0, -9.81]), [])
        self.assertEqual((f.time_report["backward"], f.time_report["duplicate"]), (1, 1))
        self.assertEqual([e.t_s for e in f.feed_imu(0.03, [0, 0, 0], [0, 0, -9.81])], [0.03])
        self.assertEqual(f.stats["epochs"], 4)

    def test_gnss(self):
        f = self.f
        f.feed_gnss(0.02, 49.0, 8.4, 110.0, [1, 1, 2])
        self.refused(["Filter.feed_gnss", "t_s", "0.015 s is before the previous fix's 0.02 s"], f.feed_gnss,
                     0.015, 49.0, 8.4, 110.0, [1, 1, 2])
        self.refused(["sigma_ned_m", "must be positive"], f.feed_gnss, 0.03, 49.0, 8.4, 110.0, [1, 0, 2])
        self.refused(["lat_deg", "91", "outside"], f.feed_gnss, 0.03, 91.0, 8.4, 110.0, [1, 1, 2])
        self.refused(["h_m", "not finite"], f.feed_gnss, 0.03, 49.0, 8.4, np.nan, [1, 1, 2])
        self.refused(["both v_ned_mps and sigma_v_ned_mps"], f.feed_gnss, 0.03, 49.0, 8.4, 110.0, [1, 1, 2],
                     v_ned_mps=[0, 0, 0])
        self.assertEqual(f.pending_fixes, 1)

    def test_arrays(self):
        f = self.f
        good = np.array([[0.02, 0, 0, 0, 0, 0, -9.81], [0.03, 0, 0, 0, 0, 0, -9.81]])
        self.refused(["feed_imu_array", "imu", "N x 7", "(2, 6)"], f.feed_imu_array, good[:, :6])
        bad = good.copy()
        bad[1, 5] = np.nan
        self.refused(["imu: row 1, column 5", "not finite"], f.feed_imu_array, bad)
        bad = good.copy()
        bad[1, 0] = np.inf
        self.refused(["imu: row 1, column 0", "not finite"], f.feed_imu_array, bad)
        self.refused(["gnss", "N x 4, 7 or 13", "(1, 5)"], f.feed_imu_array, good, np.zeros((1, 5)))
        self.refused(["gnss: row 1", "before the previous row's"], f.feed_imu_array, good,
                     np.array([[0.03, 49, 8.4, 110], [0.02, 49, 8.4, 110]]))
        self.refused(["kind", "'rates' is not one of rate, increment"], f.feed_imu_array, good, kind="rates")
        self.assertEqual(f.last_imu_t_s, 0.01)  # the input is checked before anything is fed
        out = f.feed_imu_array(good)
        self.assertEqual(out["t_s"].tolist(), [0.02, 0.03])

    def test_construction(self):
        self.refused(["Filter", "rpy_deg", "expected 3 values"], dkf.Filter, lat_deg=49, lon_deg=8, h_m=0,
                     rpy_deg=[0, 0])
        self.refused(["Filter", "lat_deg", "outside"], dkf.Filter, lat_deg=95, lon_deg=8, h_m=0)
        self.refused(["Filter: outages", "entry 0"], dkf.Filter, lat_deg=49, lon_deg=8, h_m=0, outages=[(10, -1)])
        self.refused(["Filter", "lat_deg, lon_deg and h_m together"], dkf.Filter, lat_deg=49, lon_deg=8)
        self.refused(["Filter", "rpy_deg is part of an initial state"], dkf.Filter, rpy_deg=[0, 0, 10])
        self.refused(["Filter: fix_history_s", "-1", "[0, 60]"], dkf.Filter, lat_deg=49, lon_deg=8, h_m=0,
                     fix_history_s=-1)
        # What a stream cannot do, named by its key: a mounting or clock offset to be estimated needs
        # the whole drive; without an initial state, align.mode reference has nothing to start from.
        self.refused(["Filter: config", "align.mounting: estimate"], dkf.Filter, dkf.load_config(MEMS_NHC))
        self.refused(["Filter: config", "align.imu_time_offset_s: estimate"], dkf.Filter,
                     dkf.load_config(MEMS_NHC, set=["align.mounting=none"]))
        self.refused(["Filter", "align.mode is reference"], dkf.Filter,
                     dkf.load_config(KITTI_10HZ, set=["align.mode=reference"]))
        self.refused(["--set", "nope"], dkf.load_config, KITTI_10HZ, set=["nope"])

    def test_before_the_start_and_after_the_end(self):
        cfg = dkf.load_config(MEMS_NHC, set=MEMS_GIVEN)
        f = dkf.Filter(cfg)
        self.assertEqual(f.feed_imu(0.0, [0, 0, 0], [0, 0, -9.81]), [])
        self.assertFalse(f.started)
        self.assertIsNone(f.last)
        self.assertEqual(f.stats["epochs"], 0)
        self.refused(["Filter.covariance", "has not started yet"], getattr, f, "covariance")
        self.refused(["Filter.finish", "before the filter could start", "align.min_speed_mps"], f.finish)
        g = self.f
        self.assertEqual(len(g.finish()), 0)
        self.refused(["Filter.feed_imu", "finished"], g.feed_imu, 0.02, [0, 0, 0], [0, 0, -9.81])
        self.refused(["Filter.feed_gnss", "finished"], g.feed_gnss, 0.02, 49.0, 8.4, 110.0, [1, 1, 2])
        self.refused(["Filter.finish", "finished"], g.finish)


class ModelArraysTest(unittest.TestCase):
    def test_round_trip_recurrent_and_conv(self):
        rng = np.random.default_rng(1)
        rec = {"cell": "gru", "input_size": 3, "hidden_sizes": [4, 4], "output_size": 2, "loss": "gaussian_nll",
               "input_norm": (np.arange(3.0), np.ones(3) * 2), "metadata": {"inputs": "a,b,c", "note": "x\ny"}}
        shapes = {"rnn.weight_ih_l0": (12, 3), "rnn.weight_hh_l0": (12, 4), "rnn.bias_ih_l0": (12,),
                  "rnn.bias_hh_l0": (12,), "rnn.weight_ih_l1": (12, 4), "rnn.weight_hh_l1": (12, 4),
                  "rnn.bias_ih_l1": (12,), "rnn.bias_hh_l1": (12,), "linear.weight": (4, 4), "linear.bias": (4,)}
        rec["params"] = {k: rng.standard_normal(s).astype(np.float32) for k, s in shapes.items()}
        conv = {"kind": "conv_net", "input_channels": 2, "layers": [(3, 2, 1), (3, 3, 2)], "head_size": 1,
                "dropout": 0.25,
                "params": {"conv.0.weight": np.ones((3, 2, 2)), "conv.0.bias": np.zeros(3),
                           "conv.1.weight": np.full((3, 3, 3), 0.5), "conv.1.bias": np.ones(3),
                           "head.weight": np.ones((1, 3)), "head.bias": np.zeros(1)}}
        with tempfile.TemporaryDirectory() as d:
            for name, m in (("r.dkf", rec), ("c.dkf", conv)):
                path = os.path.join(d, name)
                dkf.write_model_arrays(path, m)
                back = dkf.read_model_arrays(path)
                self.assertEqual(set(back["params"]), set(m["params"]))
                for k, v in m["params"].items():
                    np.testing.assert_array_equal(back["params"][k], np.asarray(v, dtype=np.float32), err_msg=k)
                # Written again from what was read: the same bytes.
                again = os.path.join(d, "again_" + name)
                dkf.write_model_arrays(again, back)
                self.assertEqual(pathlib.Path(path).read_bytes(), pathlib.Path(again).read_bytes())
            back = dkf.read_model_arrays(os.path.join(d, "r.dkf"))
            self.assertEqual((back["kind"], back["cell"], back["hidden_sizes"], back["loss"]),
                             ("recurrent", "gru", [4, 4], "gaussian_nll"))
            self.assertEqual(back["metadata"], rec["metadata"])
            np.testing.assert_array_equal(back["input_norm"][0], [0, 1, 2])
            self.assertIsNone(back["output_norm"])
            self.assertEqual(back["parameter_count"], sum(int(np.prod(s)) for s in shapes.values()))
            # The program reads what was written.
            info = subprocess.run([os.environ["DKF_CLI"], "model", "info", "--model", os.path.join(d, "r.dkf")],
                                  capture_output=True, text=True)
            self.assertEqual(info.returncode, 0, info.stderr)
            self.assertIn("gru", info.stdout)
            c = dkf.read_model_arrays(os.path.join(d, "c.dkf"))
            self.assertEqual((c["kind"], c["layers"], c["dropout"]), ("conv_net", [(3, 2, 1), (3, 3, 2)], 0.25))

            bad = dict(rec, params=dict(rec["params"], **{"linear.bias": np.zeros(3)}))
            with self.assertRaisesRegex(ValueError, re.escape("linear.bias has shape (3,), the sizes given need (4,)")):
                dkf.write_model_arrays(os.path.join(d, "x.dkf"), bad)
            missing = dict(rec, params={k: v for k, v in rec["params"].items() if k != "rnn.bias_hh_l1"})
            with self.assertRaisesRegex(ValueError, "no tensor 'rnn.bias_hh_l1'"):
                dkf.write_model_arrays(os.path.join(d, "x.dkf"), missing)
            with self.assertRaisesRegex(ValueError, "positive stds"):
                dkf.write_model_arrays(os.path.join(d, "x.dkf"), dict(rec, input_norm=(np.zeros(3), np.zeros(3))))
            with self.assertRaisesRegex(ValueError, "white space"):
                dkf.write_model_arrays(os.path.join(d, "x.dkf"), dict(rec, metadata={"a b": "1"}))
            self.assertFalse(os.path.exists(os.path.join(d, "x.dkf")))
            truncated = os.path.join(d, "t.dkf")
            pathlib.Path(truncated).write_bytes(pathlib.Path(d, "r.dkf").read_bytes()[:-20])
            with self.assertRaisesRegex(dkf.InputError, "t.dkf"):
                dkf.read_model_arrays(truncated)


    def test_the_fixtures_written_by_the_former_python_writer_come_back_byte_for_byte(self):
        # tests/learn/fixtures/conv_*.dkf were written by tools/learn/torch_to_dkf.py when it had its
        # own writer (tools/learn/dkf_model_format.py): the library writes the same bytes.
        with tempfile.TemporaryDirectory() as d:
            for fixture in sorted((ROOT / "tests" / "learn" / "fixtures").glob("*.dkf")):
                out = os.path.join(d, fixture.name)
                dkf.write_model_arrays(out, dkf.read_model_arrays(fixture))
                self.assertEqual(pathlib.Path(out).read_bytes(), fixture.read_bytes(), fixture.name)


def torch_available():
    try:
        import torch  # noqa: F401
        return True
    except ImportError:
        return False


@unittest.skipUnless(torch_available(), "needs python3-torch (deps/debian-packages-optional.txt)")
class ConvertersTest(unittest.TestCase):
    def test_torch_to_dkf_and_back(self):
        # The converters on the module: a torch.nn.LSTM + Linear state_dict -> .dkf -> state_dict,
        # unchanged; the tools' messages on a bad size.
        import torch
        torch.manual_seed(0)
        rnn, lin = torch.nn.LSTM(3, 5, num_layers=2), torch.nn.Linear(5, 2)
        sd = {**{"rnn." + k: v for k, v in rnn.state_dict().items()},
              **{"linear." + k: v for k, v in lin.state_dict().items()}}
        tools = ROOT / "tools" / "learn"
        with tempfile.TemporaryDirectory() as d:
            pt, model, back = (os.path.join(d, n) for n in ("m.pt", "m.dkf", "back.pt"))
            torch.save(sd, pt)
            r = subprocess.run(["/usr/bin/python3", str(tools / "torch_to_dkf.py"), "--state-dict", pt, "--cell", "lstm",
                                "--input-size", "3", "--hidden-size", "5", "--num-layers", "2", "--output-size", "2",
                                "--out", model], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            r = subprocess.run(["/usr/bin/python3", str(tools / "dkf_to_torch.py"), "--model", model, "--out", back],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("torch.nn.LSTM(3, 5, num_layers=2)", r.stdout)
            got = torch.load(back)
            self.assertEqual(sorted(got), sorted(sd))
            for k, v in sd.items():
                self.assertTrue(torch.equal(got[k], v), k)
            r = subprocess.run(["/usr/bin/python3", str(tools / "torch_to_dkf.py"), "--state-dict", pt, "--cell", "lstm",
                                "--input-size", "4", "--hidden-size", "5", "--num-layers", "2", "--output-size", "2",
                                "--out", model], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("rnn.weight_ih_l0 has shape (20, 3), the sizes given need (20, 4)", r.stderr)


class DocExampleTest(unittest.TestCase):
    def test_push_api_example_in_docs_runs(self):
        # docs/python.md's push-API example is executed as written (the first python block of the
        # section "Push API").
        text = (ROOT / "docs" / "python.md").read_text()
        section = text[text.index("## Push API"):]
        code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
        exec(compile(code, "docs/python.md (Push API)", "exec"), {})


if __name__ == "__main__":
    unittest.main()
