#!/usr/bin/python3
"""Where a process's resident memory is: runs a command, samples /proc/PID/smaps every few
milliseconds and prints the sample with the largest resident set, by mapping kind.

    scripts/rss_breakdown.py [--interval-ms 2] -- build/dkf ekf -c config/kitti_0034_100hz.yaml -o /tmp/x

Kinds: each file mapped (the program, each shared library: their code and read-only data are
file-backed and clean, their relocated data private and dirty), [heap] (the main thread's malloc
arena, grown by brk), [stack] (the main thread's), and anonymous mappings (other threads' stacks and
malloc arenas, large allocations that malloc maps on their own). A sample can miss a short peak:
/usr/bin/time's maximum (the kernel's high-water mark, also printed) is the number that counts.
"""
import argparse
import collections
import os
import subprocess
import sys
import time


def read_smaps(pid):
    """[(name, perms, size_kib, rss_kib, private_dirty_kib, anonymous_kib)] of one sample."""
    rows = []
    try:
        with open(f"/proc/{pid}/smaps") as f:
            name = perms = None
            fields = {}
            for line in f:
                parts = line.split()
                if "-" in parts[0] and len(parts) >= 5 and not parts[0].endswith(":"):
                    if name is not None:
                        rows.append((name, perms, fields))
                    perms = parts[1]
                    name = parts[5] if len(parts) > 5 else "[anon]"
                    fields = {}
                elif parts[0].endswith(":") and len(parts) >= 2 and parts[1].isdigit():
                    fields[parts[0][:-1]] = int(parts[1])
            if name is not None:
                rows.append((name, perms, fields))
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        return None
    return rows


def hiwater_kib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except (FileNotFoundError, ProcessLookupError):
        pass
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--interval-ms", type=float, default=2.0, help="sampling interval (default 2)")
    ap.add_argument("--maps", action="store_true", help="also every mapping of the sample on its own")
    ap.add_argument("command", nargs=argparse.REMAINDER, help="-- then the command")
    a = ap.parse_args()
    cmd = a.command[1:] if a.command[:1] == ["--"] else a.command
    if not cmd:
        ap.error("no command given (put it after --)")
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    best, best_total, hwm = None, -1, None
    while p.poll() is None:
        rows = read_smaps(p.pid)
        h = hiwater_kib(p.pid)
        if h is not None:
            hwm = h
        if rows:
            total = sum(r[2].get("Rss", 0) for r in rows)
            if total > best_total:
                best, best_total = rows, total
        time.sleep(a.interval_ms / 1000.0)
    if p.returncode != 0:
        print(f"command exited with {p.returncode}", file=sys.stderr)
    if best is None:
        sys.exit("no sample taken (the command ended too soon)")
    if a.maps:
        print(f"{'mapping':48} {'perms':5} {'Rss KiB':>8} {'dirty':>8} {'mapped':>9}")
        for name, perms, fl in best:
            if fl.get("Rss", 0):
                dirty = fl.get("Private_Dirty", 0) + fl.get("Shared_Dirty", 0)
                print(f"{os.path.basename(name)[:48]:48} {perms:5} {fl['Rss']:8d} {dirty:8d} {fl.get('Size', 0):9d}")
        print()
    by = collections.OrderedDict()
    for name, perms, fl in best:
        key = os.path.basename(name) if name.startswith("/") else name
        if key == "[anon]":
            key = "[anon] (thread stacks, arenas, mmap'd blocks)"
        d = by.setdefault(key, collections.Counter())
        d["rss"] += fl.get("Rss", 0)
        d["clean"] += fl.get("Private_Clean", 0) + fl.get("Shared_Clean", 0)
        d["dirty"] += fl.get("Private_Dirty", 0) + fl.get("Shared_Dirty", 0)
        d["size"] += fl.get("Size", 0)
    print(f"{'mapping':48} {'Rss KiB':>8} {'clean':>8} {'dirty':>8} {'mapped':>9}")
    for key, d in sorted(by.items(), key=lambda kv: -kv[1]["rss"]):
        if d["rss"] == 0:
            continue
        print(f"{key[:48]:48} {d['rss']:8d} {d['clean']:8d} {d['dirty']:8d} {d['size']:9d}")
    file_backed = sum(d["rss"] for k, d in by.items() if not k.startswith("["))
    print(f"{'total at the largest sample':48} {best_total:8d}   (file-backed {file_backed}, "
          f"anonymous {best_total - file_backed})")
    if hwm is not None:
        print(f"{'high-water mark (VmHWM, last read)':48} {hwm:8d}")


if __name__ == "__main__":
    main()
