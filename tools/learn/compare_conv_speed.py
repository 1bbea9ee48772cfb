#!/usr/bin/python3
"""Time PyTorch (Debian's python3-torch, CPU) on the conv net configurations of bench_conv and print both.

Runs bench_conv (or reads its --benchmark_format=json output), parses the benchmark names
(BM_ConvTrainStep/B<b>_W<w>_d<d>_threads<n>, BM_ConvPush/d<d>), times the same work in PyTorch,
and prints a Markdown table of medians with PyTorch / dkf.

The work is the same on both sides: torch.nn.Conv1d(6, 32, 5), ReLU, torch.nn.Conv1d(32, 32, 5,
dilation=d), ReLU, torch.nn.Linear(32, 2) on every output position, float32. A training step is
zero_grad, the forward over B windows of W samples, and the backward of a fixed output gradient
(y.backward(dY)); no optimizer update on either side. For push(), PyTorch has no streaming
convolution: its row is the forward of one receptive-field window (17 samples at d = 3) at batch 1
under torch.no_grad(), the least work PyTorch needs for one new output.

PyTorch runs in a child process per thread count, with OPENBLAS_NUM_THREADS and OMP_NUM_THREADS
set before torch is imported and torch.set_num_threads(n). The child lists the BLAS libraries in
/proc/self/maps; a row is refused when libopenblas is not loaded (only the reference BLAS).

  /usr/bin/python3 tools/learn/compare_conv_speed.py --bench build/bench/bench_conv
  /usr/bin/python3 tools/learn/compare_conv_speed.py --bench-json conv.json
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

TRAIN_RE = re.compile(r"^BM_ConvTrainStep/B(\d+)_W(\d+)_d(\d+)_threads(\d+)")
PUSH_RE = re.compile(r"^BM_ConvPush/d(\d+)")
TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def time_median(fn, repetitions, min_time):
    """Median over repetitions of the mean time of one call, in ms."""
    fn()  # warm-up: allocator, first touch of the buffers
    out = []
    for _ in range(repetitions):
        n, start = 0, time.perf_counter()
        while True:
            fn()
            n += 1
            elapsed = time.perf_counter() - start
            if elapsed >= min_time:
                break
        out.append(elapsed / n * 1e3)
    return statistics.median(out)


def blas_libraries():
    libs = set()
    with open("/proc/self/maps") as f:
        for line in f:
            path = line.split()[-1] if len(line.split()) >= 6 else ""
            base = os.path.basename(path)
            if "blas" in base or "lapack" in base or "mkl" in base or "dnnl" in base:
                libs.add(path)
    return sorted(libs)


def worker(threads, cases, repetitions, min_time):
    import torch

    torch.set_num_threads(threads)

    def net(d):
        torch.manual_seed(1)
        return (torch.nn.Conv1d(6, 32, 5), torch.nn.Conv1d(32, 32, 5, dilation=d), torch.nn.Linear(32, 2))

    def forward(mods, x):
        c1, c2, head = mods
        return head(torch.relu(c2(torch.relu(c1(x)))).transpose(1, 2))

    results = {}
    for name, kind, B, W, d in cases:
        mods = net(d)
        params = [p for m in mods for p in m.parameters()]
        if kind == "train":
            x = torch.randn(B, 6, W)
            dy = torch.randn(B, W - 4 - 4 * d, 2)

            def step():
                for p in params:
                    p.grad = None
                forward(mods, x).backward(dy)

            results[name] = time_median(step, repetitions, min_time)
        else:
            x = torch.randn(1, 6, 1 + 4 + 4 * d)

            def step():
                with torch.no_grad():
                    forward(mods, x)

            results[name] = time_median(step, repetitions, min_time)
    # After the work: the BLAS is loaded lazily on some builds.
    json.dump({"torch": torch.__version__, "threads": torch.get_num_threads(), "blas": blas_libraries(),
               "ms": results}, sys.stdout)


def run_bench(binary, flt, repetitions, min_time):
    cmd = [binary, "--benchmark_format=json", "--benchmark_repetitions=%d" % repetitions,
           "--benchmark_report_aggregates_only=true", "--benchmark_min_time=%g" % min_time]
    if flt:
        cmd.append("--benchmark_filter=" + flt)
    print("running:", " ".join(cmd), file=sys.stderr)
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def show(ms):
    return "%.3g us" % (ms * 1e3) if ms < 1 else "%.4g ms" % ms


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--bench", help="path to bench_conv, run now")
    src.add_argument("--bench-json", help="bench_conv --benchmark_format=json output")
    ap.add_argument("--filter", default="", help="benchmark name regex, for both sides")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--min-time", type=float, default=0.5, help="seconds per repetition")
    ap.add_argument("--save-json", help="also write bench_conv's JSON here")
    ap.add_argument("--worker", type=int, help=argparse.SUPPRESS)  # internal: thread count
    ap.add_argument("--cases", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        return worker(args.worker, json.loads(args.cases), args.repetitions, args.min_time)
    if not (args.bench or args.bench_json):
        ap.error("give --bench or --bench-json")

    data = run_bench(args.bench, args.filter, args.repetitions, args.min_time) if args.bench else json.load(open(args.bench_json))
    if args.save_json:
        with open(args.save_json, "w") as f:
            json.dump(data, f, indent=1)
    ours = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = re.sub(r"/(real_time|iterations:\d+)", "", b.get("run_name", b["name"]))
        ours.setdefault(name, []).append(b["real_time"] * TO_MS[b["time_unit"]])
    flt = re.compile(args.filter) if args.filter else None
    by_threads = {}
    for name in ours:
        if flt and not flt.search(name):
            continue
        m = TRAIN_RE.match(name)
        if m:
            B, W, d, th = map(int, m.groups())
            by_threads.setdefault(th, []).append((name, "train", B, W, d))
            continue
        m = PUSH_RE.match(name)
        if m:
            by_threads.setdefault(1, []).append((name, "push", 1, 0, int(m.group(1))))
    rows, notes = [], []
    for th, cases in sorted(by_threads.items()):
        env = dict(os.environ, OPENBLAS_NUM_THREADS=str(th), OMP_NUM_THREADS=str(th))
        cmd = [sys.executable, os.path.abspath(__file__), "--worker", str(th), "--cases", json.dumps(cases),
               "--repetitions", str(args.repetitions), "--min-time", str(args.min_time)]
        print("torch, %d thread(s): %s" % (th, ", ".join(c[0] for c in cases)), file=sys.stderr, flush=True)
        res = json.loads(subprocess.run(cmd, env=env, check=True, capture_output=True, text=True).stdout)
        openblas = [l for l in res["blas"] if "openblas" in os.path.basename(l)]
        notes.append("threads %d: torch %s, torch.get_num_threads() = %d, BLAS loaded: %s"
                     % (th, res["torch"], res["threads"], ", ".join(res["blas"]) or "none"))
        for name, *_ in cases:
            t = res["ms"][name] if openblas else None
            rows.append((name, th, statistics.median(ours[name]), t))
    print("%d CPUs; medians of %d repetitions of >= %g s each" % (os.cpu_count(), args.repetitions, args.min_time))
    for n in notes:
        print("- " + n)
    print()
    print("| benchmark | threads | dkf | PyTorch | PyTorch / dkf |")
    print("|---|---:|---:|---:|---:|")
    for name, th, d, t in rows:
        if t is None:
            print("| %s | %d | %s | refused: libopenblas not loaded (reference BLAS only) | |" % (name, th, show(d)))
        else:
            print("| %s | %d | %s | %s | %.2f |" % (name, th, show(d), show(t), t / d))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
