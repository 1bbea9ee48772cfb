// Model files (docs/model-format.md) as NumPy arrays: the parameters under PyTorch's state_dict
// keys, for converters to and from other frameworks (tools/learn/torch_to_dkf.py, dkf_to_torch.py).
// The file is read and written by the library's own serializer (io::read_model_file, ...), so the
// Python side never re-implements the format.
#include <fmt/core.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <map>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "common/error.hpp"
#include "io/model/model_file.hpp"

namespace dkf::python {

namespace {

using FloatInput = py::array_t<float, py::array::c_style | py::array::forcecast>;

/// A slot's tensor shape as PyTorch's state_dict holds it: biases ("linear.bias",
/// "rnn.bias_ih_l0") 1-D, a Conv1d weight (out, in, kernel), other weights (rows, cols).
std::vector<py::ssize_t> slot_shape(const learn::ParamSlot& s, int conv_kernel) {
  const std::size_t dot = s.name.rfind('.');
  if (s.cols == 1 && dot != std::string::npos && s.name.compare(dot + 1, 4, "bias") == 0)
    return {s.rows};
  if (conv_kernel > 0) return {s.rows, s.cols / conv_kernel, conv_kernel};
  return {s.rows, s.cols};
}

std::string shape_tuple(const std::vector<py::ssize_t>& shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

/// The kernel of the conv layer a slot belongs to ("conv.<l>.weight"), 0 for any other slot.
int conv_kernel_of(const std::string& name, const learn::ConvNetSpec* spec) {
  if (!spec || name.rfind("conv.", 0) != 0 || name.size() < 7 ||
      name.compare(name.size() - 7, 7, ".weight") != 0)
    return 0;
  const int l = std::stoi(name.substr(5));
  return spec->layers[static_cast<std::size_t>(l)].kernel;
}

template <class Net>
py::dict params_of(const Net& net, const learn::ConvNetSpec* conv) {
  py::dict params;
  for (const auto& s : net.parameter_slots()) {
    py::array_t<float> a(slot_shape(s, conv_kernel_of(s.name, conv)));
    std::copy(net.parameters().data() + s.offset, net.parameters().data() + s.offset + s.size(),
              a.mutable_data());
    params[py::str(s.name)] = a;
  }
  return params;
}

py::object norm_of(const learn::Normalizer<float>& n) {
  if (n.empty()) return py::none();
  py::array_t<float> mean(n.size()), std(n.size());
  std::copy(n.mean.data(), n.mean.data() + n.size(), mean.mutable_data());
  std::copy(n.std.data(), n.std.data() + n.size(), std.mutable_data());
  return py::make_tuple(mean, std);
}

template <class Net>
void set_params(Net& net, const py::dict& model, const learn::ConvNetSpec* conv) {
  if (!model.contains("params"))
    throw InputError("write_model_arrays: model: no 'params' (dict of state_dict key -> array)");
  const py::dict params = model["params"].cast<py::dict>();
  for (const auto& s : net.parameter_slots()) {
    if (!params.contains(s.name))
      throw InputError(fmt::format("write_model_arrays: params: no tensor '{}'", s.name));
    const auto a = params[py::str(s.name)].template cast<FloatInput>();
    const std::vector<py::ssize_t> want = slot_shape(s, conv_kernel_of(s.name, conv));
    const std::vector<py::ssize_t> got(a.shape(), a.shape() + a.ndim());
    if (got != want)
      throw InputError(fmt::format("{} has shape {}, the sizes given need {}", s.name,
                                   shape_tuple(got), shape_tuple(want)));
    std::copy(a.data(), a.data() + a.size(), net.parameters().data() + s.offset);
  }
  for (const auto& item : params) {
    const std::string key = item.first.cast<std::string>();
    bool known = false;
    for (const auto& s : net.parameter_slots()) known |= s.name == key;
    if (!known)
      throw InputError(fmt::format(
          "write_model_arrays: params: '{}' is not a tensor of a model of these sizes", key));
  }
}

learn::Normalizer<float> norm_from(const py::dict& model, const char* key, Eigen::Index n) {
  learn::Normalizer<float> out;
  if (!model.contains(key) || model[key].is_none()) return out;
  const auto pair = model[key].cast<std::pair<FloatInput, FloatInput>>();
  const FloatInput& mean = pair.first;
  const FloatInput& std = pair.second;
  bool ok = mean.size() == n && std.size() == n;
  for (py::ssize_t i = 0; ok && i < std.size(); ++i) ok = std.data()[i] > 0.0f;
  if (!ok)
    throw InputError(
        fmt::format("write_model_arrays: {}: a normalizer needs {} means and {} "
                    "positive stds",
                    key, n, n));
  out.mean = Eigen::Map<const learn::Vec<float>>(mean.data(), n);
  out.std = Eigen::Map<const learn::Vec<float>>(std.data(), n);
  return out;
}

template <class T>
T required(const py::dict& model, const char* key) {
  if (!model.contains(key))
    throw InputError(fmt::format("write_model_arrays: model: no '{}'", key));
  return model[key].cast<T>();
}

template <class T>
T optional_key(const py::dict& model, const char* key, T fallback) {
  return model.contains(key) ? model[key].cast<T>() : fallback;
}

py::dict read_model_arrays(const std::filesystem::path& path) {
  std::string kind;
  {
    py::gil_scoped_release nogil;
    kind = io::read_model_kind(path);
  }
  py::dict m;
  m["kind"] = kind;
  if (kind == "conv_net") {
    learn::ConvNet<float> net;
    {
      py::gil_scoped_release nogil;
      net = io::read_conv_net_file(path);
    }
    const auto& s = net.spec();
    m["input_channels"] = s.input_channels;
    py::list layers;
    for (const auto& l : s.layers) layers.append(py::make_tuple(l.channels, l.kernel, l.dilation));
    m["layers"] = layers;
    m["head_size"] = s.head_size;
    m["dropout"] = s.dropout;
    m["input_normalizer"] = net.input_normalizer.size();
    m["metadata"] = net.metadata;
    m["parameter_count"] = net.parameter_count();
    m["params"] = params_of(net, &s);
    m["input_norm"] = norm_of(net.input_normalizer);
    return m;
  }
  learn::SequenceModel<float> net;
  {
    py::gil_scoped_release nogil;
    net = io::read_model_file(path);
  }
  const auto& s = net.spec();
  m["cell"] = std::string(learn::to_string(s.cell));
  m["input_size"] = s.input_size;
  m["hidden_sizes"] = s.hidden_sizes;
  m["output_size"] = s.output_size;
  m["loss"] = std::string(learn::to_string(s.loss));
  m["output_mode"] = std::string(learn::to_string(s.output_mode));
  m["input_normalizer"] = net.input_normalizer.size();
  m["output_normalizer"] = net.output_normalizer.size();
  m["metadata"] = net.metadata;
  m["parameter_count"] = net.parameter_count();
  m["params"] = params_of(net, nullptr);
  m["input_norm"] = norm_of(net.input_normalizer);
  m["output_norm"] = norm_of(net.output_normalizer);
  return m;
}

void write_model_arrays(const std::filesystem::path& path, const py::dict& model) {
  const std::string kind = optional_key<std::string>(model, "kind", "recurrent");
  const auto metadata = optional_key<std::map<std::string, std::string>>(model, "metadata", {});
  if (kind == "conv_net") {
    learn::ConvNetSpec spec;
    spec.input_channels = required<int>(model, "input_channels");
    spec.layers.clear();
    for (const auto& [ch, ker, dil] :
         required<std::vector<std::tuple<int, int, int>>>(model, "layers"))
      spec.layers.push_back({ch, ker, dil});
    spec.head_size = required<int>(model, "head_size");
    spec.dropout = optional_key<double>(model, "dropout", 0.0);
    spec.validate();
    learn::ConvNet<float> net(spec);
    set_params(net, model, &spec);
    net.input_normalizer = norm_from(model, "input_norm", spec.input_channels);
    net.metadata = metadata;
    py::gil_scoped_release nogil;
    io::write_model_file(path, net);
    return;
  }
  if (kind != "recurrent")
    throw InputError(fmt::format(
        "write_model_arrays: model['kind']: '{}' is not one of recurrent, conv_net", kind));
  learn::ModelSpec spec;
  const std::string where = "write_model_arrays: model";
  spec.cell = learn::parse_cell(required<std::string>(model, "cell"), where + "['cell']");
  spec.input_size = required<int>(model, "input_size");
  spec.hidden_sizes = required<std::vector<int>>(model, "hidden_sizes");
  spec.output_size = required<int>(model, "output_size");
  spec.loss =
      learn::parse_loss(optional_key<std::string>(model, "loss", "mse"), where + "['loss']");
  spec.output_mode = learn::parse_output_mode(
      optional_key<std::string>(model, "output_mode", "sequence"), where + "['output_mode']");
  spec.validate();
  learn::SequenceModel<float> net(spec);
  set_params(net, model, nullptr);
  net.input_normalizer = norm_from(model, "input_norm", spec.input_size);
  net.output_normalizer = norm_from(model, "output_norm", spec.output_size);
  net.metadata = metadata;
  py::gil_scoped_release nogil;
  io::write_model_file(path, net);
}

}  // namespace

void init_model_arrays(py::module_& m) {
  m.def("read_model_arrays", &read_model_arrays, py::arg("path"),
        "Reads any dkf model file (docs/model-format.md) into a dict: kind ('recurrent' | "
        "'conv_net'), the sizes (recurrent: cell, input_size, hidden_sizes, output_size, loss, "
        "output_mode; conv_net: input_channels, layers [(channels, kernel, dilation)], "
        "head_size, dropout), metadata (dict), parameter_count, params (PyTorch state_dict key -> "
        "float32 array: 'rnn.weight_ih_l0', ..., 'linear.bias'; 'conv.0.weight' (out, in, "
        "kernel), ..., 'head.bias'), input_norm / output_norm (None or (mean, std)). Raises "
        "dkf.InputError naming the path and what is wrong.");
  m.def("write_model_arrays", &write_model_arrays, py::arg("path"), py::arg("model"),
        "Writes a model file (atomically) from a dict in read_model_arrays' layout (kind "
        "defaults to 'recurrent', loss to 'mse', output_mode to 'sequence', dropout to 0; "
        "parameter_count and the *_normalizer counts are not needed). Every tensor of the sizes "
        "given is required with its exact shape; raises dkf.InputError naming the tensor "
        "otherwise, ValueError for a metadata key with white space.");
}

}  // namespace dkf::python
