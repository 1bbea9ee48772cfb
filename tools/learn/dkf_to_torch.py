#!/usr/bin/python3
"""Convert a dkf model file into a PyTorch state_dict (torch.save), keys "rnn.*" for a
torch.nn.RNN/LSTM/GRU and "linear.*" for the torch.nn.Linear after it (a conv net file: "conv.<l>.*"
for an nn.ModuleList of nn.Conv1d and "head.*" for its nn.Linear), and print the module
definitions that load it. Normalizers and metadata are printed: PyTorch modules have no place
for them. All layers must have the same hidden size (a torch multi-layer module's constraint).

  /usr/bin/python3 tools/learn/dkf_to_torch.py --model m.dkf --out m.pt
"""
import argparse
import os
import sys

import torch

# The model file is read by the library itself, through the Python module (docs/python.md).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dkf_module import import_dkf  # noqa: E402


def convert_conv(a, m):
    sd = {k: torch.from_numpy(v) for k, v in m["params"].items()}
    torch.save(sd, a.out)
    n_in, mods = m["input_channels"], []
    for ch, ker, dil in m["layers"]:
        mods.append("torch.nn.Conv1d(%d, %d, %d, dilation=%d)" % (n_in, ch, ker, dil))
        n_in = ch
    print("wrote %s: conv = torch.nn.ModuleList([%s]), each followed by ReLU and Dropout(%g); "
          "head = torch.nn.Linear(%d, %d) on the (batch, time, channels) features"
          % (a.out, ", ".join(mods), m["dropout"], n_in, m["head_size"]))
    if m["input_norm"] is not None:
        mean, std = m["input_norm"]
        print("input normalizer: mean %s std %s" % (mean.tolist(), std.tolist()))
    for k, v in m["metadata"].items():
        print("meta %s: %s" % (k, v))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    dkf = import_dkf("dkf_to_torch.py")
    try:
        m = dkf.read_model_arrays(a.model)
    except (ValueError, OSError) as e:
        sys.exit(str(e))
    if m["kind"] == "conv_net":
        return convert_conv(a, m)
    hs = m["hidden_sizes"]
    if len(set(hs)) != 1:
        sys.exit("%s: hidden sizes %s differ; torch.nn.%s needs one size for all layers" % (a.model, hs, m["cell"].upper()))
    sd = {k: torch.from_numpy(v) for k, v in m["params"].items()}
    torch.save(sd, a.out)
    cls = {"rnn": "RNN", "lstm": "LSTM", "gru": "GRU"}[m["cell"]]
    head = m["output_size"] * (2 if m["loss"] == "gaussian_nll" else 1)
    print("wrote %s: rnn = torch.nn.%s(%d, %d, num_layers=%d)%s; linear = torch.nn.Linear(%d, %d)"
          % (a.out, cls, m["input_size"], hs[0], len(hs), "" if m["cell"] != "rnn" else " (tanh)", hs[0], head))
    print("loss %s, output mode %s" % (m["loss"], m["output_mode"]))
    for name in ("input", "output"):
        if m[name + "_norm"] is not None:
            mean, std = m[name + "_norm"]
            print("%s normalizer: mean %s std %s" % (name, mean.tolist(), std.tolist()))
    for k, v in m["metadata"].items():
        print("meta %s: %s" % (k, v))


if __name__ == "__main__":
    main()
