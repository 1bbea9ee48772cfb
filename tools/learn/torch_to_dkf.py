#!/usr/bin/python3
"""Convert a PyTorch model (torch.nn.LSTM, RNN or GRU followed by torch.nn.Linear, saved with
torch.save(model.state_dict(), FILE)) into a dkf model file (docs/model-format.md).

The sizes come from the command line and are checked against the tensors. The recurrent module's
keys are found by --rnn-prefix (default: the prefix of the key ending in weight_ih_l0) and the
linear layer's by --linear-prefix (default: the other 2-D weight). Weights move without
reshuffling: dkf keeps PyTorch's gate order (i, f, g, o; r, z, n) and both bias vectors.

  /usr/bin/python3 tools/learn/torch_to_dkf.py --state-dict m.pt --cell lstm --input-size 15 \\
      --hidden-size 128 --num-layers 1 --output-size 15 --out m.dkf
"""
import argparse
import sys

import torch

import dkf_model_format as fmt


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--state-dict", required=True)
    ap.add_argument("--cell", required=True, choices=["rnn", "lstm", "gru"])
    ap.add_argument("--input-size", type=int, required=True)
    ap.add_argument("--hidden-size", type=int, required=True)
    ap.add_argument("--num-layers", type=int, default=1)
    ap.add_argument("--output-size", type=int, required=True,
                    help="outputs; the Linear has twice as many rows for --loss gaussian_nll (means, then log stds)")
    ap.add_argument("--loss", default="mse", choices=["mse", "gaussian_nll"])
    ap.add_argument("--output-mode", default="sequence", choices=["sequence", "last_step"])
    ap.add_argument("--rnn-prefix")
    ap.add_argument("--linear-prefix")
    ap.add_argument("--input-names", help="comma-separated, stored as metadata 'inputs'")
    ap.add_argument("--output-names", help="comma-separated, stored as metadata 'outputs'")
    ap.add_argument("--input-mean", help="comma-separated normalizer (x - mean) / std applied to inputs")
    ap.add_argument("--input-std")
    ap.add_argument("--output-mean", help="comma-separated: outputs are y * std + mean")
    ap.add_argument("--output-std")
    ap.add_argument("--meta", action="append", default=[], help="KEY=VALUE metadata, repeatable")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()

    sd = torch.load(a.state_dict, map_location="cpu")
    if not isinstance(sd, dict):
        sys.exit("%s: not a state_dict (save model.state_dict(), not the model)" % a.state_dict)
    rp = a.rnn_prefix
    if rp is None:
        found = [k[: -len("weight_ih_l0")] for k in sd if k.endswith("weight_ih_l0")]
        if len(found) != 1:
            sys.exit("%s: cannot tell the recurrent module's keys (%s); give --rnn-prefix" % (a.state_dict, found))
        rp = found[0]
    lp = a.linear_prefix
    if lp is None:
        found = [k[: -len("weight")] for k, v in sd.items() if k.endswith("weight") and v.dim() == 2 and not k.startswith(rp)]
        if len(found) != 1:
            sys.exit("%s: cannot tell the linear layer's keys (%s); give --linear-prefix" % (a.state_dict, found))
        lp = found[0]
    params = {}
    for k in range(a.num_layers):
        for name in ("weight_ih", "weight_hh", "bias_ih", "bias_hh"):
            key = "%s%s_l%d" % (rp, name, k)
            if key not in sd:
                sys.exit("%s: no tensor %s (bias=False modules are not supported)" % (a.state_dict, key))
            params["rnn.%s_l%d" % (name, k)] = sd[key].detach().float().numpy()
    for name in ("weight", "bias"):
        if lp + name not in sd:
            sys.exit("%s: no tensor %s" % (a.state_dict, lp + name))
        params["linear." + name] = sd[lp + name].detach().float().numpy()

    def floats(s, n, what):
        if s is None:
            return None
        v = [float(x) for x in s.split(",")]
        if len(v) != n:
            sys.exit("%s needs %d values, got %d" % (what, n, len(v)))
        return v

    def norm(mean, std, n, what):
        if (mean is None) != (std is None):
            sys.exit("give both %s-mean and %s-std" % (what, what))
        return None if mean is None else (floats(mean, n, what + "-mean"), floats(std, n, what + "-std"))

    meta = dict(kv.split("=", 1) for kv in a.meta)
    meta.setdefault("converted_from", a.state_dict)
    if a.input_names:
        meta["inputs"] = a.input_names
    if a.output_names:
        meta["outputs"] = a.output_names
    try:
        fmt.write(a.out, a.cell, a.input_size, [a.hidden_size] * a.num_layers, a.output_size, params,
                  loss=a.loss, output_mode=a.output_mode,
                  input_norm=norm(a.input_mean, a.input_std, a.input_size, "input"),
                  output_norm=norm(a.output_mean, a.output_std, a.output_size, "output"), metadata=meta)
    except ValueError as e:
        sys.exit("%s: %s" % (a.state_dict, e))
    print("wrote", a.out)


if __name__ == "__main__":
    main()
