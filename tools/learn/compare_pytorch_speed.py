#!/usr/bin/python3
"""Time PyTorch (Debian's python3-torch, CPU) on the configurations of bench_learn and print the ratio.

Runs bench_learn (or reads its --benchmark_format=json output), parses the benchmark names
(BM_<Cell>TrainStep/B<b>_T<t>_H<h>_threads<n>, BM_<Cell>Step/H<h>), times the same work in PyTorch
in this same run, and prints a Markdown table of medians with torch / dkf.

The work timed is the same on both sides: a one-layer torch.nn.RNN (tanh) or torch.nn.LSTM with 15
inputs, followed by torch.nn.Linear to 15 outputs; a training step is zero_grad, forward over the
whole sequence, mean squared error, backward, and an SGD update with the learning rate
0.05 / (1 + k * 5e-3); a streaming step is one time step at batch 1 with the carried state, under
torch.no_grad().

  /usr/bin/python3 tools/learn/compare_pytorch_speed.py --bench build/bench/bench_learn
  /usr/bin/python3 tools/learn/compare_pytorch_speed.py --bench-json results.json --filter H128
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

import torch

FEATURES = 15
TRAIN_RE = re.compile(r"^BM_(Rnn|Lstm)TrainStep/B(\d+)_T(\d+)_H(\d+)_threads(\d+)")
STEP_RE = re.compile(r"^BM_(Rnn|Lstm)Step/H(\d+)")
TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def make(cell, hidden):
    rnn = torch.nn.LSTM(FEATURES, hidden) if cell == "Lstm" else torch.nn.RNN(FEATURES, hidden, nonlinearity="tanh")
    return rnn, torch.nn.Linear(hidden, FEATURES)


def time_median(fn, repetitions, min_time, max_iters=None):
    """Median over repetitions of the mean time of one call, in ms."""
    fn()  # warm-up: allocator, first-touch of the buffers
    out = []
    for _ in range(repetitions):
        n, start = 0, time.perf_counter()
        while True:
            fn()
            n += 1
            elapsed = time.perf_counter() - start
            if elapsed >= min_time or (max_iters and n >= max_iters):
                break
        out.append(elapsed / n * 1e3)
    return statistics.median(out)


def torch_train(cell, B, T, H, threads, repetitions, min_time):
    torch.set_num_threads(threads)
    torch.manual_seed(1)
    rnn, lin = make(cell, H)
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

    big = H >= 1000
    return time_median(step, 1 if big else repetitions, 0 if big else min_time, 1 if big else None)


def torch_stream(cell, H, repetitions, min_time):
    torch.set_num_threads(1)
    torch.manual_seed(1)
    rnn, lin = make(cell, H)
    xs = torch.randn(64, 1, 1, FEATURES)
    state = [None, 0]

    def step():
        with torch.no_grad():
            y, state[0] = rnn(xs[state[1]], state[0])
            lin(y)
        state[1] = (state[1] + 1) & 63

    return time_median(step, repetitions, min_time)


def run_bench(binary, flt, repetitions, min_time):
    cmd = [binary, "--benchmark_format=json", "--benchmark_repetitions=%d" % repetitions,
           "--benchmark_report_aggregates_only=true", "--benchmark_min_time=%g" % min_time]
    if flt:
        cmd.append("--benchmark_filter=" + flt)
    print("running:", " ".join(cmd), file=sys.stderr)
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def show(ms):
    return "%.3g us" % (ms * 1e3) if ms < 1 else "%.4g ms" % ms if ms < 1e4 else "%.4g s" % (ms / 1e3)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--bench", help="path to bench_learn, run now")
    src.add_argument("--bench-json", help="bench_learn --benchmark_format=json output")
    ap.add_argument("--filter", default="", help="benchmark name regex, for both sides")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--min-time", type=float, default=0.5, help="seconds per repetition")
    ap.add_argument("--save-json", help="also write bench_learn's JSON here")
    args = ap.parse_args()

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
    rows = []
    print("dkf medians: " + ", ".join("%s %s" % (k, show(statistics.median(v))) for k, v in ours.items()),
          file=sys.stderr, flush=True)
    for name, times in ours.items():
        if flt and not flt.search(name):
            continue
        dkf_ms = statistics.median(times)
        m = TRAIN_RE.match(name)
        if m:
            cell, B, T, H, th = m.group(1), *map(int, m.groups()[1:])
            print("torch:", name, file=sys.stderr)
            t_ms = torch_train(cell, B, T, H, th, args.repetitions, args.min_time)
            rows.append((name, th, dkf_ms, t_ms))
            print("  dkf %s, torch %s" % (show(dkf_ms), show(t_ms)), file=sys.stderr, flush=True)
            continue
        m = STEP_RE.match(name)
        if m:
            print("torch:", name, file=sys.stderr)
            t_ms = torch_stream(m.group(1), int(m.group(2)), args.repetitions, args.min_time)
            rows.append((name, 1, dkf_ms, t_ms))
            print("  dkf %s, torch %s" % (show(dkf_ms), show(t_ms)), file=sys.stderr, flush=True)
    print("torch %s, %d CPUs; medians of %d repetitions (H >= 1000 training: 1 iteration per "
          "repetition for dkf, 1 run for torch)" % (torch.__version__, os.cpu_count(), args.repetitions))
    print()
    print("| benchmark | threads | dkf | PyTorch | PyTorch / dkf |")
    print("|---|---:|---:|---:|---:|")
    for name, th, d, t in rows:
        print("| %s | %d | %s | %s | %.2f |" % (name, th, show(d), show(t), t / d))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
