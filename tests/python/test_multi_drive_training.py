"""Multi-drive training pinned (issue 23, docs/results/multi_drive_training.md): `dkf train` on three
short KITTI drive spans given with several -d (tests/dkf/golden/multi_drive_train.yaml, fixed seed,
four epochs), against tests/dkf/golden/multi_drive_training.txt.

Two levels, because the trained weights depend on the float products' rounding:
- portable: each drive's training and validation span, the window count and the first epoch's
  training and validation loss (relative 1e-4: the drives in reverse order move them by 0.5 %, other
  batches or another normalisation would too; no change of the float kernels tried, AVX-512 or Eigen's,
  moved a printed digit of a first epoch);
- exact: the SHA-256 of the model file, for the instruction path the hash was recorded on (the
  AVX-512 kernel of learn/gemm.cpp or Eigen's products; a path without a recorded hash is skipped).

DKF_UPDATE_GOLDEN=1 rewrites the file's entries for this machine (only for a change of the training
on purpose: say so in the commit). Plain unittest run by CTest (tests/CMakeLists.txt) with DKF_CLI
and DKF_SOURCE_DIR.
"""
import hashlib
import os
import pathlib
import re
import subprocess
import tempfile
import unittest

ROOT = pathlib.Path(os.environ.get("DKF_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("DKF_CLI", str(ROOT / "build" / "dkf"))
CONFIG = "tests/dkf/golden/multi_drive_train.yaml"
GOLDEN = ROOT / "tests" / "dkf" / "golden" / "multi_drive_training.txt"
# Three short spans of different dates and lengths: all of 0016 (28 s), the first 40 s of the others.
DRIVES = ["2011_09_30_drive_0016", "2011_10_03_drive_0047", "2011_09_30_drive_0020"]
UNTIL_S = "40"
LOSS_RTOL = 1e-4


def instruction_path():
    """Which float products the training runs on: learn/gemm.cpp takes AVX-512 when the CPU has it."""
    try:
        flags = pathlib.Path("/proc/cpuinfo").read_text()
    except OSError:
        return "unknown"
    return "avx512" if re.search(r"\bavx512f\b", flags) else "eigen"


def train(drives, model):
    cmd = [CLI, "train", "-c", CONFIG, "-m", str(model), "--until", UNTIL_S]
    for d in drives:
        cmd += ["-d", f"data/kitti/raw_sync/{d}_oxts"]
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if out.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed ({out.returncode}):\n{out.stderr}")
    spans = re.findall(r"^dkf train: (.*: training on .*)$", out.stdout, re.M)
    epochs = re.findall(r"^  epoch (\d+)/\d+  loss (\S+)  val (\S+)", out.stdout, re.M)
    windows = re.search(r"^dkf train: (\d+) windows", out.stdout, re.M)
    if not spans or not epochs or not windows:
        raise AssertionError(f"unexpected output of {' '.join(cmd)}:\n{out.stdout}")
    return {
        "spans": spans,
        "windows": int(windows.group(1)),
        "loss": float(epochs[0][1]),
        "val": float(epochs[0][2]),
        "sha256": hashlib.sha256(pathlib.Path(model).read_bytes()).hexdigest(),
    }


def read_golden():
    g = {}
    if GOLDEN.exists():
        for line in GOLDEN.read_text().splitlines():
            if line and not line.startswith("#"):
                key, _, value = line.partition(" ")
                g[key] = value
    return g


def write_golden(got, path):
    g = read_golden()
    g.update({f"span{i}": s for i, s in enumerate(got["spans"])})
    g.update({"windows": str(got["windows"]), "epoch1_loss": repr(got["loss"]),
              "epoch1_val": repr(got["val"]), f"sha256.{path}": got["sha256"]})
    header = ("# tests/python/test_multi_drive_training.py: DKF_UPDATE_GOLDEN=1 rewrites this file\n"
              "# (sha256.<path>: the model file's hash on that instruction path)\n")
    GOLDEN.write_text(header + "".join(f"{k} {v}\n" for k, v in sorted(g.items())))


class MultiDriveTraining(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.got = train(DRIVES, pathlib.Path(cls.tmp.name) / "model.dkfm")
        cls.path = instruction_path()
        if os.environ.get("DKF_UPDATE_GOLDEN"):
            write_golden(cls.got, cls.path)
        cls.want = read_golden()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_spans_and_windows(self):
        self.assertTrue(self.want, f"{GOLDEN} is missing or empty")
        want_spans = [self.want[k] for k in sorted(self.want) if k.startswith("span")]
        self.assertEqual(self.got["spans"], want_spans)
        self.assertEqual(self.got["windows"], int(self.want["windows"]))

    def test_first_epoch_losses(self):
        for key, got in (("epoch1_loss", self.got["loss"]), ("epoch1_val", self.got["val"])):
            want = float(self.want[key])
            self.assertLess(abs(got - want), LOSS_RTOL * abs(want), f"{key}: {got} vs {want}")

    def test_model_file_is_byte_identical(self):
        key = f"sha256.{self.path}"
        if key not in self.want:
            self.skipTest(f"no model hash recorded for the {self.path} path")
        self.assertEqual(self.got["sha256"], self.want[key], "the trained model changed")

    def test_the_order_of_the_drives_is_seen(self):
        # The check above must be able to fail: the same drives in the reverse order are other
        # batches, so both the first epoch and the model differ.
        rev = train(DRIVES[::-1], pathlib.Path(self.tmp.name) / "reversed.dkfm")
        self.assertEqual(rev["windows"], self.got["windows"])
        self.assertNotEqual(rev["sha256"], self.got["sha256"])
        self.assertGreater(abs(rev["loss"] - self.got["loss"]), 10 * LOSS_RTOL * abs(self.got["loss"]))


if __name__ == "__main__":
    unittest.main()
