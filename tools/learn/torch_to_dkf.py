#!/usr/bin/python3
"""Convert a PyTorch model (torch.nn.LSTM, RNN or GRU followed by torch.nn.Linear, or with --kind
conv_net a stack of torch.nn.Conv1d followed by a torch.nn.Linear head, saved with
torch.save(model.state_dict(), FILE)) into a dkf model file (docs/model-format.md).

The sizes come from the command line and are checked against the tensors. The recurrent module's
keys are found by --rnn-prefix (default: the prefix of the key ending in weight_ih_l0) and the
linear layer's by --linear-prefix (default: the other 2-D weight). Weights move without
reshuffling: dkf keeps PyTorch's gate order (i, f, g, o; r, z, n) and both bias vectors.

  /usr/bin/python3 tools/learn/torch_to_dkf.py --state-dict m.pt --cell lstm --input-size 15 \\
      --hidden-size 128 --num-layers 1 --output-size 15 --out m.dkf
  /usr/bin/python3 tools/learn/torch_to_dkf.py --kind conv_net --state-dict c.pt --input-size 6 \
      --layers 32:5:1,32:5:3 --output-size 2 --out c.dkf

Conv nets: the Conv1d modules' keys are <--conv-prefix><l>.weight / .bias (default "conv."), the
head's <--linear-prefix>weight / bias (default "head."); each Conv1d must have padding 0, stride 1
and a bias, and is followed by ReLU (and dropout in training) in the PyTorch model.
"""
import argparse
import os
import sys

import torch

# The model file is written by the library itself, through the Python module (docs/python.md).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dkf_module import import_dkf  # noqa: E402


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


def metadata(a):
    meta = dict(kv.split("=", 1) for kv in a.meta)
    meta.setdefault("converted_from", a.state_dict)
    if a.input_names:
        meta["inputs"] = a.input_names
    if a.output_names:
        meta["outputs"] = a.output_names
    return meta


def convert_conv(a, sd, dkf):
    if not a.layers:
        sys.exit("--layers is required for a conv net (channels:kernel:dilation, comma-separated)")
    try:
        layers = [tuple(int(x) for x in tok.split(":")) for tok in a.layers.split(",")]
        if any(len(l) != 3 or min(l) < 1 for l in layers):
            raise ValueError
    except ValueError:
        sys.exit("--layers %s: need positive channels:kernel:dilation per layer, comma-separated" % a.layers)
    if a.output_mean is not None or a.output_std is not None:
        sys.exit("a conv net has no output normalizer (--output-mean/--output-std)")
    lp = a.linear_prefix or "head."
    params = {}
    for k in range(len(layers)):
        for name in ("weight", "bias"):
            key = "%s%d.%s" % (a.conv_prefix, k, name)
            if key not in sd:
                sys.exit("%s: no tensor %s (bias=False Conv1d is not supported; see --conv-prefix)" % (a.state_dict, key))
            params["conv.%d.%s" % (k, name)] = sd[key].detach().float().numpy()
    def layer_index(key):
        rest = key[len(a.conv_prefix):].split(".")[0]
        return int(rest) if key.startswith(a.conv_prefix) and rest.isdigit() else -1

    extra = [k for k in sd if layer_index(k) >= len(layers)]
    if extra:
        sys.exit("%s: tensors %s beyond the %d layers of --layers" % (a.state_dict, extra, len(layers)))
    for name in ("weight", "bias"):
        if lp + name not in sd:
            sys.exit("%s: no tensor %s (see --linear-prefix)" % (a.state_dict, lp + name))
        params["head." + name] = sd[lp + name].detach().float().numpy()
    try:
        dkf.write_model_arrays(a.out, {"kind": "conv_net", "input_channels": a.input_size, "layers": layers,
                                       "head_size": a.output_size, "dropout": a.dropout, "params": params,
                                       "input_norm": norm(a.input_mean, a.input_std, a.input_size, "input"),
                                       "metadata": metadata(a)})
    except ValueError as e:
        sys.exit("%s: %s" % (a.state_dict, e))
    print("wrote", a.out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--state-dict", required=True)
    ap.add_argument("--kind", default="recurrent", choices=["recurrent", "conv_net"])
    ap.add_argument("--cell", choices=["rnn", "lstm", "gru"], help="recurrent: the cell type")
    ap.add_argument("--input-size", type=int, required=True, help="input features (conv net: channels)")
    ap.add_argument("--hidden-size", type=int, help="recurrent: hidden size")
    ap.add_argument("--layers", help="conv net: channels:kernel:dilation per Conv1d, comma-separated")
    ap.add_argument("--dropout", type=float, default=0.0, help="conv net: training dropout, kept as a record")
    ap.add_argument("--conv-prefix", default="conv.")
    ap.add_argument("--num-layers", type=int, default=1)
    ap.add_argument("--output-size", type=int, required=True,
                    help="outputs; the Linear has twice as many rows for --loss gaussian_nll (means, then log stds); "
                         "conv net: the head's rows")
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
    dkf = import_dkf("torch_to_dkf.py")

    sd = torch.load(a.state_dict, map_location="cpu")
    if not isinstance(sd, dict):
        sys.exit("%s: not a state_dict (save model.state_dict(), not the model)" % a.state_dict)
    if a.kind == "conv_net":
        return convert_conv(a, sd, dkf)
    for opt in ("cell", "hidden_size"):
        if getattr(a, opt) is None:
            sys.exit("--%s is required for a recurrent model" % opt.replace("_", "-"))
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

    meta = metadata(a)
    try:
        dkf.write_model_arrays(a.out, {"kind": "recurrent", "cell": a.cell, "input_size": a.input_size,
                                       "hidden_sizes": [a.hidden_size] * a.num_layers,
                                       "output_size": a.output_size, "loss": a.loss, "output_mode": a.output_mode,
                                       "params": params,
                                       "input_norm": norm(a.input_mean, a.input_std, a.input_size, "input"),
                                       "output_norm": norm(a.output_mean, a.output_std, a.output_size, "output"),
                                       "metadata": meta})
    except ValueError as e:
        sys.exit("%s: %s" % (a.state_dict, e))
    print("wrote", a.out)


if __name__ == "__main__":
    main()
