"""The command line against its documentation (docs/configuration.md, "Command line"): every option
that `dkf <command> --help` lists is in the first table of that command's section, and every option
of the table is one the command has; the exit status of usage errors; the defaults in --help.

Plain unittest, no Python module needed: run by CTest (tests/CMakeLists.txt) with DKF_CLI, the dkf
program, and DKF_SOURCE_DIR, the source tree.
"""
import os
import pathlib
import re
import subprocess
import unittest

ROOT = pathlib.Path(os.environ.get("DKF_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("DKF_CLI", str(ROOT / "build" / "dkf"))
DOC = ROOT / "docs" / "configuration.md"
# The commands whose options docs/configuration.md tabulates (dkf run, train, experiment: docs/dkf.md).
COMMANDS = (["ekf"], ["motion", "train"], ["motion", "tune"], ["stream"], ["lag"])


def help_options(command):
    """The option names (-c, --config, ...) of `dkf COMMAND --help`, without --help."""
    out = subprocess.run([CLI, *command, "--help"], capture_output=True, text=True, check=True).stdout
    names = set()
    in_options = False
    for line in out.splitlines():
        if line.startswith("Options:"):
            in_options = True
            continue
        if in_options and line and not line.startswith(" "):
            break  # the next block (Subcommands:, the footer)
        m = re.match(r"^  (-\S+)", line)
        if in_options and m:
            # "-c,--config", "--no-vehicle-frame{false}"
            first = re.sub(r"\{[^}]*\}$", "", m.group(1))
            names.update(n for n in first.split(",") if n.startswith("-"))
    names -= {"-h", "--help"}
    return names


def doc_options(command):
    """The option names in the first table under the heading "### `dkf COMMAND`"."""
    text = DOC.read_text()
    heading = "### `dkf " + " ".join(command) + "`"
    start = text.index(heading + "\n")  # ValueError: no section for the command
    end = min((i for i in (text.find("\n### ", start + 1), text.find("\n## ", start + 1)) if i >= 0),
              default=len(text))
    rows, seen_table = [], False
    for line in text[start:end].splitlines():
        if line.startswith("|"):
            seen_table = True
            rows.append(line)
        elif seen_table:
            break
    names = set()
    for row in rows[2:]:  # after the header and the |---| line
        first_cell = row.split("|")[1]
        for code in re.findall(r"`([^`]*)`", first_cell):
            names.update(re.findall(r"(?<![\w-])(--?[A-Za-z][\w-]*)", code))
    return names


class CliDocsTest(unittest.TestCase):
    def test_every_option_is_documented_and_every_documented_option_exists(self):
        for command in COMMANDS:
            with self.subTest(command=" ".join(command)):
                cli, doc = help_options(command), doc_options(command)
                self.assertTrue(cli, "no options parsed from --help")
                self.assertEqual(sorted(cli - doc), [], "in --help, not in docs/configuration.md's table")
                self.assertEqual(sorted(doc - cli), [], "in docs/configuration.md's table, not in --help")

    def test_dkf_ekf_keeps_at_most_twelve_options(self):
        # The daily ones; every other setting is a key reachable with --set (docs/configuration.md).
        long_names = {n for n in help_options(["ekf"]) if n.startswith("--")}
        self.assertLessEqual(len(long_names), 12, sorted(long_names))
        self.assertIn("--set", long_names)

    def test_help_shows_the_defaults_and_the_exit_statuses(self):
        out = subprocess.run([CLI, "ekf", "--help"], capture_output=True, text=True, check=True).stdout
        self.assertIn("--out TEXT=results/ekf", out)
        self.assertIn("--motion-use TEXT=nhc,stops", out)
        top = subprocess.run([CLI, "--help"], capture_output=True, text=True, check=True).stdout
        self.assertIn("Exit status: 0 success", top)
        self.assertIn("2 a usage or input error", top)

    def test_usage_errors_exit_with_2(self):
        # CLI11's own errors (an unknown option: 109, a missing file: 105 before) and dkf's input
        # errors share one status.
        for args, words in ((["ekf", "--no-such-option"], "--no-such-option"),
                            (["ekf", "-c", "/nonexistent/c.yaml"], "/nonexistent/c.yaml"),
                            (["ekf", "--nhc", "-1"], "must be 0 or more"),
                            (["ekf", "--set", "filter.innovation_gate_chi2=abc"],
                             "--set filter.innovation_gate_chi2=abc"),
                            (["ekf", "--set", "filter.gnss_gm_tau_s=5"], "moved to experimental.gnss_gm_tau_s"),
                            (["ekf", "--gate", "0"], "--gate"),
                            (["motion", "train", "-c", str(ROOT / "config" / "kitti_0034_10hz.yaml"), "--train",
                              "@0:1", "-o", "/nonexistent/m.dkfm", "--estimate-lever"], "--estimate-lever"),
                            ([], "")):
            with self.subTest(args=args):
                r = subprocess.run([CLI, *args], capture_output=True, text=True)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertIn(words, r.stderr)


if __name__ == "__main__":
    unittest.main()
