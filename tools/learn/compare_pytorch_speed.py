#!/usr/bin/python3
"""Time PyTorch (Debian's python3-torch, CPU) on the configurations of bench_learn, interleaved with
bench_learn itself, and print a Markdown table of medians with the ratio torch / dkf.

The work timed is the same on both sides: a one-layer torch.nn.RNN (tanh) or torch.nn.LSTM with 15
inputs, followed by torch.nn.Linear to 15 outputs; a training step is zero_grad, forward over the
whole sequence, mean squared error, backward, and an SGD update with the learning rate
0.05 / (1 + k * 5e-3); a streaming step is one time step at batch 1 with the carried state, under
torch.no_grad().

A fair peer: PyTorch multiplies matrices with whatever libblas.so.3 Debian's alternatives point at.
The script reads /proc/self/maps of the PyTorch process to name the BLAS it loaded, and refuses to
run on the reference BLAS (libblas3), which no PyTorch user has, unless --allow-reference-blas is
given, in which case every PyTorch number is marked. Install OpenBLAS with
  apt-get install -y libopenblas0-pthread      (deps/debian-packages-optional.txt)
Each thread count runs PyTorch in its own process with OPENBLAS_NUM_THREADS, OMP_NUM_THREADS and
MKL_NUM_THREADS set to it and OMP_WAIT_POLICY=passive (the BLAS reads them when it loads); dkf's
bench_learn gets OMP_WAIT_POLICY=passive too.

Interleaved: each of --rounds rounds runs bench_learn once (one repetition of every selected
benchmark) and then one PyTorch process per thread count (one repetition of every selected
configuration); odd rounds start with PyTorch. The table gives the median over rounds of each side.
Training at H >= 1000 is one step per repetition, and runs in the first --big-rounds rounds only.

  /usr/bin/python3 tools/learn/compare_pytorch_speed.py --bench build/bench/bench_learn \
      --filter 'H128|H64' --rounds 5
  /usr/bin/python3 tools/learn/compare_pytorch_speed.py --bench build/bench/bench_learn \
      --filter 'TrainStep/B800' --rounds 1
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

FEATURES = 15
TRAIN_RE = re.compile(r"^BM_(Rnn|Lstm)TrainStep/B(\d+)_T(\d+)_H(\d+)_threads(\d+)")
STEP_RE = re.compile(r"^BM_(Rnn|Lstm)Step/H(\d+)")
TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
BIG_H = 1000


# ---------------------------------------------------------------- the PyTorch side (a worker process)

def classify_blas(path):
    for kind, pat in (("openblas", r"openblas"), ("mkl", r"mkl"), ("blis", r"blis"), ("reference", r"/blas/libblas\.so")):
        if re.search(pat, path):
            return kind
    return "?"


def loaded_blas():
    """(kind, path) of the BLAS whose sgemm_ this process calls: 'openblas', 'mkl', 'blis',
    'reference' or '?'. Debian's PyTorch links libblas.so.3; several BLAS can be mapped at once
    (OpenBLAS's liblapack.so.3 beside a reference libblas.so.3 put first by LD_LIBRARY_PATH), so
    the answer is the file that holds the sgemm_ of the library loaded under that name."""
    maps = []
    with open("/proc/self/maps") as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 6:
                lo, hi = (int(x, 16) for x in parts[0].split("-"))
                maps.append((lo, hi, os.path.realpath(parts[-1])))
    if any(os.path.basename(p).startswith("libblas.so") for _, _, p in maps):
        import ctypes
        lib = ctypes.CDLL("libblas.so.3")  # the one already loaded under that name
        addr = ctypes.cast(lib.sgemm_, ctypes.c_void_p).value
        for lo, hi, p in maps:
            if lo <= addr < hi:
                return classify_blas(p), p
    paths = sorted({p for _, _, p in maps if re.search(r"lib(open)?blas|libmkl|libblis", os.path.basename(p))})
    for p in paths:
        if classify_blas(p) != "?":
            return classify_blas(p), p
    return "?", ", ".join(paths) or "no BLAS mapped"


def time_once(fn, min_time, max_iters=None):
    """Mean wall and process CPU time of one call over at least min_time seconds (or max_iters
    calls), in ms."""
    n, start, cpu0 = 0, time.perf_counter(), time.process_time()
    while True:
        fn()
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_time or (max_iters and n >= max_iters):
            return elapsed / n * 1e3, (time.process_time() - cpu0) / n * 1e3


def torch_models(torch, cell, hidden):
    rnn = torch.nn.LSTM(FEATURES, hidden) if cell == "Lstm" else torch.nn.RNN(FEATURES, hidden, nonlinearity="tanh")
    return rnn, torch.nn.Linear(hidden, FEATURES)


def torch_train_fn(torch, cell, B, T, H):
    torch.manual_seed(1)
    rnn, lin = torch_models(torch, cell, H)
    params = list(rnn.parameters()) + list(lin.parameters())
    opt = torch.optim.SGD(params, lr=0.05)
    x = torch.randn(T, B, FEATURES)
    y = torch.randn(T, B, FEATURES)
    k = [0]

    def step():
        for g in opt.param_groups:
            g["lr"] = 0.05 / (1 + k[0] * 5e-3)  # Torch7's learningRateDecay, as the paper used
        opt.zero_grad()
        out = lin(rnn(x)[0])
        loss = torch.nn.functional.mse_loss(out, y)
        loss.backward()
        opt.step()
        k[0] += 1

    return step


def torch_stream_fn(torch, cell, H):
    torch.manual_seed(1)
    rnn, lin = torch_models(torch, cell, H)
    xs = torch.randn(64, 1, 1, FEATURES)
    state = [None, 0]

    def step():
        with torch.no_grad():
            y, state[0] = rnn(xs[state[1]], state[0])
            lin(y)
        state[1] = (state[1] + 1) & 63

    return step


def worker(spec):
    """Runs in a child process whose environment fixes the thread count; prints JSON."""
    import torch
    threads, min_time = spec["threads"], spec["min_time"]
    torch.set_num_threads(threads)
    torch.ones(64, 64) @ torch.ones(64, 64)  # loads the BLAS
    kind, path = loaded_blas()
    out = {"torch": torch.__version__, "blas": kind, "blas_path": path, "threads": threads,
           "torch_threads": torch.get_num_threads(), "times_ms": {}, "cpu_ms": {}}
    for name in spec["names"]:
        m = TRAIN_RE.match(name)
        if m:
            cell, B, T, H = m.group(1), *map(int, m.groups()[1:4])
            fn = torch_train_fn(torch, cell, B, T, H)
            big = H >= BIG_H
        else:
            m = STEP_RE.match(name)
            fn = torch_stream_fn(torch, m.group(1), int(m.group(2)))
            big = False
        fn()  # warm-up: allocator, first touch of the buffers
        out["times_ms"][name], out["cpu_ms"][name] = time_once(fn, 0 if big else min_time, 1 if big else None)
    json.dump(out, sys.stdout)


def run_torch(names, threads, min_time):
    env = dict(os.environ)
    for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env[v] = str(threads)
    env["OMP_WAIT_POLICY"] = "passive"
    spec = json.dumps({"threads": threads, "min_time": min_time, "names": names})
    r = subprocess.run([sys.executable, os.path.abspath(__file__), "--torch-worker", spec], env=env,
                       check=True, capture_output=True, text=True)
    return json.loads(r.stdout)


# ---------------------------------------------------------------- the dkf side and the table

def parse_bench(data):
    """name -> [(wall ms, CPU ms of the main thread)]"""
    ours = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = re.sub(r"/(real_time|iterations:\d+)", "", b.get("run_name", b["name"]))
        u = TO_MS[b["time_unit"]]
        ours.setdefault(name, []).append((b["real_time"] * u, b["cpu_time"] * u))
    return ours


def run_bench(binary, flt, min_time):
    cmd = [binary, "--benchmark_format=json", "--benchmark_min_time=%g" % min_time]
    if flt:
        cmd.append("--benchmark_filter=" + flt)
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    return parse_bench(json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout))


def threads_of(name):
    m = TRAIN_RE.match(name)
    return int(m.group(5)) if m else 1


def is_big(name):
    m = TRAIN_RE.match(name)
    return bool(m) and int(m.group(4)) >= BIG_H


def show(ms):
    return "%.3g us" % (ms * 1e3) if ms < 1 else "%.4g ms" % ms if ms < 1e4 else "%.4g s" % (ms / 1e3)


def log(*a):
    print(*a, file=sys.stderr, flush=True)


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--torch-worker":
        return worker(json.loads(sys.argv[2]))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--bench", help="path to bench_learn, run now, interleaved with PyTorch")
    src.add_argument("--bench-json", help="bench_learn --benchmark_format=json output (not interleaved)")
    ap.add_argument("--filter", default="", help="benchmark name regex, for both sides")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds (medians over them)")
    ap.add_argument("--big-rounds", type=int, default=1, help="rounds that include H >= 1000 training")
    ap.add_argument("--min-time", type=float, default=0.5, help="seconds per repetition")
    ap.add_argument("--allow-reference-blas", action="store_true",
                    help="time PyTorch even on Debian's reference BLAS (rows marked)")
    ap.add_argument("--save-json", help="write every round's times of both sides here")
    args = ap.parse_args()

    # Which names: from bench_learn's list (or the given JSON), filtered.
    if args.bench:
        listed = subprocess.run([args.bench, "--benchmark_list_tests=true"] +
                                (["--benchmark_filter=" + args.filter] if args.filter else []),
                                check=True, capture_output=True, text=True).stdout.split()
        names = [re.sub(r"/(real_time|iterations:\d+)", "", n) for n in listed]
    else:
        given = parse_bench(json.load(open(args.bench_json)))
        flt = re.compile(args.filter) if args.filter else None
        names = [n for n in given if not flt or flt.search(n)]
    names = [n for n in names if TRAIN_RE.match(n) or STEP_RE.match(n)]
    if not names:
        sys.exit("compare_pytorch_speed: no benchmark matches the filter %r" % args.filter)
    thread_counts = sorted({threads_of(n) for n in names})

    # The BLAS check before any timing: a child with the 1-thread environment.
    probe = run_torch([], 1, 0)
    log("PyTorch %s loaded %s BLAS: %s" % (probe["torch"], probe["blas"], probe["blas_path"]))
    reference = probe["blas"] == "reference"
    if reference and not args.allow_reference_blas:
        sys.exit("compare_pytorch_speed: PyTorch loaded Debian's reference BLAS (%s), which no PyTorch "
                 "user has; install OpenBLAS (apt-get install -y libopenblas0-pthread) or pass "
                 "--allow-reference-blas to time it anyway, marked" % probe["blas_path"])

    dkf = {n: [] for n in names}  # (wall, CPU) per round
    torch_t = {n: [] for n in names}
    blas_seen = set()
    load = [os.getloadavg()[0]]
    rounds = 1 if args.bench_json else args.rounds
    for r in range(rounds):
        sel = [n for n in names if not is_big(n) or r < args.big_rounds]
        if not sel:
            break

        def dkf_side():
            if args.bench_json:
                got = {n: given[n] for n in sel}
            else:
                flt = "^(" + "|".join(re.escape(n) for n in sel) + ")(/|$)"
                got = run_bench(args.bench, flt, args.min_time)
            for n in sel:
                dkf[n].extend(got.get(n, []))

        def torch_side():
            for th in thread_counts:
                mine = [n for n in sel if threads_of(n) == th]
                if mine:
                    res = run_torch(mine, th, args.min_time)
                    blas_seen.add("%s (%s)" % (res["blas"], res["blas_path"]))
                    for n, t in res["times_ms"].items():
                        torch_t[n].append((t, res["cpu_ms"][n]))

        sides = (torch_side, dkf_side) if r % 2 else (dkf_side, torch_side)
        for side in sides:
            side()
        load.append(os.getloadavg()[0])
        log("round %d/%d done, load average %.1f" % (r + 1, rounds, load[-1]))
        for n in sel:
            log("  %s: dkf %s (CPU %s), torch %s (CPU %s)" % (n, show(dkf[n][-1][0]), show(dkf[n][-1][1]),
                                                             show(torch_t[n][-1][0]), show(torch_t[n][-1][1])))

    if args.save_json:
        with open(args.save_json, "w") as f:
            json.dump({"dkf_ms": dkf, "torch_ms": torch_t, "blas": sorted(blas_seen), "load": load}, f, indent=1)
    mark = " (reference BLAS)" if reference else ""
    print("PyTorch %s on %s; %d CPUs; load average (1 min) %.1f-%.1f during the runs; medians of %d "
          "interleaved rounds (H >= %d training: %d round(s), one step each)"
          % (probe["torch"], ", ".join(sorted(blas_seen)) or probe["blas"], os.cpu_count(), min(load),
             max(load), rounds, BIG_H, min(args.big_rounds, rounds)))
    print()
    # Wall time is what a user waits for; on a loaded machine it also measures the share of a core
    # each side got, so the CPU time of 1-thread rows (all the work is on one thread) is shown too.
    print("| benchmark | threads | dkf | PyTorch%s | PyTorch / dkf | CPU: dkf | CPU: PyTorch | CPU ratio | rounds |"
          % mark)
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n in names:
        if not dkf[n] or not torch_t[n]:
            continue
        d, t = (statistics.median(x[0] for x in v) for v in (dkf[n], torch_t[n]))
        cpu = "| | | "
        if threads_of(n) == 1:
            dc, tc = (statistics.median(x[1] for x in v) for v in (dkf[n], torch_t[n]))
            cpu = "| %s | %s | %.2f " % (show(dc), show(tc), tc / dc)
        print("| %s | %d | %s | %s | %.2f %s| %d |" % (n, threads_of(n), show(d), show(t), t / d, cpu, len(dkf[n])))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
