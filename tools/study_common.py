"""What the study scripts of docs/gnss-integrity.md share: the repository root, the wait on a shared
machine (DKF_WAIT_WHILE), the split of a command line at "--" (the rest goes to dkf ekf), and the
replacement of a configuration's study: section. Imported by the scripts beside it (tools/ is on the
path of a script run from there)."""
import os
import re
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def wait_quiet():
    """With DKF_WAIT_WHILE=FILE set, waits while FILE exists (another user of the machine takes timings)."""
    flag = os.environ.get("DKF_WAIT_WHILE")
    while flag and os.path.exists(flag):
        time.sleep(20)


def split_dkf_args(argv=None):
    """(the script's own arguments, the options after "--" for dkf ekf)."""
    argv = sys.argv[1:] if argv is None else argv
    if "--" not in argv:
        return argv, []
    i = argv.index("--")
    return argv[:i], argv[i + 1:]


def with_study(text, lengths, per_length, first_start_s, last_end_s=0.0):
    """The configuration text with its study: section (block or flow style) replaced by one of these
    outage lengths (s), outages per length, first start and last end (0: the drive's end)."""
    text = re.sub(r"^study:.*\n(?:  .*\n)*", "", text, flags=re.M)
    last = f", last_end_s: {last_end_s:g}" if last_end_s else ""
    return text + (f"study: {{lengths_s: [{', '.join(f'{v:g}' for v in lengths)}], per_length: {per_length}, "
                   f"first_start_s: {first_start_s:g}{last}}}\n")
