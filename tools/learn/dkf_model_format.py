"""Read and write dkf model files (docs/model-format.md) from Python, with numpy only."""
import os
import struct
import zlib

import numpy as np

VERSION = 1
GATES = {"rnn": 1, "lstm": 4, "gru": 3}


def slot_shapes(cell, input_size, hidden_sizes, head_size):
    """(state_dict key, shape) in the order of the flat parameter buffer."""
    g = GATES[cell]
    out, n_in = [], input_size
    for k, h in enumerate(hidden_sizes):
        out += [("rnn.weight_ih_l%d" % k, (g * h, n_in)), ("rnn.weight_hh_l%d" % k, (g * h, h)),
                ("rnn.bias_ih_l%d" % k, (g * h,)), ("rnn.bias_hh_l%d" % k, (g * h,))]
        n_in = h
    out += [("linear.weight", (head_size, n_in)), ("linear.bias", (head_size,))]
    return out


def conv_slot_shapes(input_channels, layers, head_size):
    """Conv net: (state_dict key, shape) in buffer order; layers: (channels, kernel, dilation)."""
    out, n_in = [], input_channels
    for k, (ch, ker, _dil) in enumerate(layers):
        out += [("conv.%d.weight" % k, (ch, n_in, ker)), ("conv.%d.bias" % k, (ch,))]
        n_in = ch
    out += [("head.weight", (head_size, n_in)), ("head.bias", (head_size,))]
    return out


def escape(s):
    return s.replace("\\", "\\\\").replace("\n", "\\n")


def unescape(s):
    out, i = [], 0
    while i < len(s):
        if s[i] == "\\" and i + 1 < len(s):
            out.append("\n" if s[i + 1] == "n" else s[i + 1])
            i += 2
        else:
            out.append(s[i])
            i += 1
    return "".join(out)


def _seal_and_write(path, header, payload):
    body = ("\n".join(header) + "\n").encode() + payload
    body += b"crc32 %08x\n" % zlib.crc32(body)
    tmp = "%s.tmp.%d" % (path, os.getpid())  # then rename: never a half-written model
    with open(tmp, "wb") as f:
        f.write(body)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _meta_lines(metadata):
    out = []
    for k, v in sorted((metadata or {}).items()):
        if not k or any(c.isspace() for c in k):
            raise ValueError("metadata key %r is empty or has white space" % k)
        out.append("meta %s %s" % (k, escape(v)))
    return out


def write_conv(path, input_channels, layers, head_size, params, dropout=0.0, input_norm=None, metadata=None):
    """A conv net file (kind conv_net). layers: [(channels, kernel, dilation)]; params: dict key ->
    numpy array with the shapes of conv_slot_shapes(); input_norm: (mean, std) or None."""
    flat = []
    for key, shape in conv_slot_shapes(input_channels, layers, head_size):
        a = np.asarray(params[key], dtype=np.float32)
        if a.shape != shape:
            raise ValueError("%s has shape %s, the sizes given need %s" % (key, a.shape, shape))
        flat.append(a.reshape(-1))
    payload = np.concatenate(flat).astype("<f4").tobytes()
    header = ["dkf-model %d" % VERSION, "kind conv_net", "input_channels %d" % input_channels,
              "layers " + " ".join("%d:%d:%d" % tuple(l) for l in layers), "head_size %d" % head_size,
              "dropout %.17g" % dropout, "input_normalizer %d" % (0 if input_norm is None else input_channels)]
    if input_norm is not None:
        mean, std = (np.asarray(v, dtype="<f4").reshape(-1) for v in input_norm)
        if mean.size != input_channels or std.size != input_channels or not (std > 0).all():
            raise ValueError("the input normalizer needs %d means and %d positive stds" % (input_channels, input_channels))
        payload += mean.tobytes() + std.tobytes()
    header += _meta_lines(metadata)
    header.append("parameters %d float32" % sum(a.size for a in flat))
    header.append("data %d" % len(payload))
    _seal_and_write(path, header, payload)


def write(path, cell, input_size, hidden_sizes, output_size, params, loss="mse", output_mode="sequence",
          input_norm=None, output_norm=None, metadata=None):
    """params: dict key -> numpy array, keys as slot_shapes(). *_norm: (mean, std) or None."""
    head = output_size * (2 if loss == "gaussian_nll" else 1)
    flat = []
    for key, shape in slot_shapes(cell, input_size, hidden_sizes, head):
        a = np.asarray(params[key], dtype=np.float32)
        if a.shape != shape:
            raise ValueError("%s has shape %s, the sizes given need %s" % (key, a.shape, shape))
        flat.append(a.reshape(-1))
    payload = np.concatenate(flat).astype("<f4").tobytes()
    header = ["dkf-model %d" % VERSION, "cell " + cell, "input_size %d" % input_size,
              "hidden_sizes " + " ".join(str(h) for h in hidden_sizes), "output_size %d" % output_size,
              "loss " + loss, "output_mode " + output_mode]
    for name, norm, n in (("input_normalizer", input_norm, input_size), ("output_normalizer", output_norm, output_size)):
        header.append("%s %d" % (name, 0 if norm is None else n))
    for norm, n in ((input_norm, input_size), (output_norm, output_size)):
        if norm is not None:
            mean, std = (np.asarray(v, dtype="<f4").reshape(-1) for v in norm)
            if mean.size != n or std.size != n or not (std > 0).all():
                raise ValueError("a normalizer needs %d means and %d positive stds" % (n, n))
            payload += mean.tobytes() + std.tobytes()
    header += _meta_lines(metadata)
    n_params = sum(a.size for a in flat)
    header.append("parameters %d float32" % n_params)
    header.append("data %d" % len(payload))
    _seal_and_write(path, header, payload)


def read(path):
    data = open(path, "rb").read()
    if not data.startswith(b"dkf-model "):
        raise ValueError("%s: not a dkf-model file" % path)
    if len(data) < 15 or data[-15:-9] != b"crc32 ":
        raise ValueError("%s: truncated: the checksum trailer is missing" % path)
    body = data[:-15]
    if b"%08x" % zlib.crc32(body) != data[-9:-1]:
        raise ValueError("%s: checksum mismatch: the file is corrupted or was altered" % path)
    m = {"metadata": {}, "kind": "recurrent"}
    pos = 0
    while True:
        end = body.index(b"\n", pos)
        line = body[pos:end].decode()
        pos = end + 1
        key, _, value = line.partition(" ")
        if key == "dkf-model":
            if int(value) > VERSION:
                raise ValueError("%s: format version %s is newer than this script reads" % (path, value))
        elif key == "kind":
            m["kind"] = value
        elif key in ("input_size", "output_size", "input_normalizer", "output_normalizer", "input_channels",
                     "head_size"):
            m[key] = int(value)
        elif key == "hidden_sizes":
            m[key] = [int(v) for v in value.split()]
        elif key == "layers":
            m[key] = [tuple(int(x) for x in tok.split(":")) for tok in value.split()]
        elif key == "dropout":
            m[key] = float(value)
        elif key in ("cell", "loss", "output_mode"):
            m[key] = value
        elif key == "meta":
            k, _, v = value.partition(" ")
            m["metadata"][k] = unescape(v)
        elif key == "parameters":
            m["parameter_count"] = int(value.split()[0])
        elif key == "data":
            break
    payload = np.frombuffer(body[pos:], dtype="<f4")
    if m["kind"] == "conv_net":
        return _read_conv_payload(m, payload)
    if m["kind"] != "recurrent":
        raise ValueError("%s: unknown model kind %r" % (path, m["kind"]))
    head = m["output_size"] * (2 if m["loss"] == "gaussian_nll" else 1)
    params, off = {}, 0
    for key, shape in slot_shapes(m["cell"], m["input_size"], m["hidden_sizes"], head):
        n = int(np.prod(shape))
        params[key] = payload[off:off + n].reshape(shape).copy()
        off += n
    m["params"] = params
    for name, n in (("input", m["input_size"]), ("output", m["output_size"])):
        if m[name + "_normalizer"]:
            m[name + "_norm"] = (payload[off:off + n].copy(), payload[off + n:off + 2 * n].copy())
            off += 2 * n
        else:
            m[name + "_norm"] = None
    return m


def _read_conv_payload(m, payload):
    params, off = {}, 0
    for key, shape in conv_slot_shapes(m["input_channels"], m["layers"], m["head_size"]):
        n = int(np.prod(shape))
        params[key] = payload[off:off + n].reshape(shape).copy()
        off += n
    m["params"] = params
    n = m["input_channels"]
    m["input_norm"] = (payload[off:off + n].copy(), payload[off + n:off + 2 * n].copy()) if m["input_normalizer"] else None
    return m
