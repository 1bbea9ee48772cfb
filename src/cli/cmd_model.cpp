// dkf model: inspect a sequence-model file and run it over a CSV sequence, so that a model trained
// here or converted from PyTorch (tools/learn/) can be checked and deployed.
#include <fmt/core.h>

#include <memory>
#include <sstream>
#include <string>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "io/formats/matrix_csv.hpp"
#include "io/model/model_file.hpp"

namespace cmd_model {
namespace {

struct EvalArgs {
  std::string model, input, output;
};

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(item);
  return v;
}

void eval(const EvalArgs& a) {
  auto model = dkf::io::read_model_file(a.model);
  const auto in = dkf::io::read_matrix_csv(a.input);
  const auto& spec = model.spec();
  if (in.values.cols() != spec.input_size)
    throw dkf::InputError(a.input + ": has " + std::to_string(in.values.cols()) +
                          " columns, the model " + a.model + " takes " +
                          std::to_string(spec.input_size) + " inputs");
  if (const auto it = model.metadata.find("inputs");
      it != model.metadata.end() && !in.header.empty()) {
    if (split_names(it->second) != in.header)
      throw dkf::InputError(a.input +
                            ": line 1: the header names the columns differently from the "
                            "model's inputs (" +
                            it->second + ")");
  }
  std::vector<std::string> names;
  if (const auto it = model.metadata.find("outputs"); it != model.metadata.end())
    names = split_names(it->second);
  if (int(names.size()) != spec.output_size) {
    names.clear();
    for (int k = 0; k < spec.output_size; ++k) names.push_back("y" + std::to_string(k));
  }
  dkf::io::MatrixCsv out;
  out.header = names;
  if (spec.loss == dkf::learn::LossType::GaussianNll)
    for (int k = 0; k < spec.output_size; ++k) out.header.push_back(names[k] + "_std");
  out.values.resize(in.values.rows(), spec.head_size());
  // Streaming, as the filter runs it: one step at a time with the carried state.
  model.reset_state();
  dkf::learn::Vec<float> x(spec.input_size);
  for (Eigen::Index t = 0; t < in.values.rows(); ++t) {
    x = in.values.row(t).transpose().cast<float>();
    out.values.row(t) = model.step(x).cast<double>().transpose();
  }
  if (!out.values.allFinite())
    throw dkf::NumericalError("model eval: a non-finite output from " + a.model);
  dkf::io::write_matrix_csv(a.output, out);
  fmt::print("{}: {} steps through {} ({} {}x{}) -> {}\n", a.input, in.values.rows(), a.model,
             dkf::learn::to_string(spec.cell), spec.hidden_sizes.size(), spec.hidden_sizes.front(),
             a.output);
}

void conv_info(const std::string& path) {
  const auto m = dkf::io::read_conv_net_file(path);
  const auto& s = m.spec();
  fmt::print(
      "model file: {}\nkind: conv_net\ninput channels: {}\nlayers (channels:kernel:dilation):",
      path, s.input_channels);
  for (const auto& l : s.layers) fmt::print(" {}:{}:{}", l.channels, l.kernel, l.dilation);
  fmt::print(
      "\nreceptive field: {} samples\nhead size: {}\ntraining dropout: {}\nparameters: {}\n"
      "normalized inputs: {}\n",
      s.receptive_field(), s.head_size, s.dropout, m.parameter_count(),
      m.input_normalizer.empty() ? "no" : "yes");
  for (const auto& [k, v] : m.metadata) fmt::print("meta {}: {}\n", k, v);
}

void info(const std::string& path) {
  if (dkf::io::read_model_kind(path) == "conv_net") return conv_info(path);
  const auto m = dkf::io::read_model_file(path);
  const auto& s = m.spec();
  fmt::print("model file: {}\ncell: {}\ninput size: {}\nhidden sizes:", path,
             dkf::learn::to_string(s.cell), s.input_size);
  for (int h : s.hidden_sizes) fmt::print(" {}", h);
  fmt::print(
      "\noutput size: {}\nloss: {}\noutput mode: {}\nparameters: {}\nnormalized inputs: {}\n"
      "normalized outputs: {}\n",
      s.output_size, dkf::learn::to_string(s.loss), dkf::learn::to_string(s.output_mode),
      m.parameter_count(), m.input_normalizer.empty() ? "no" : "yes",
      m.output_normalizer.empty() ? "no" : "yes");
  for (const auto& [k, v] : m.metadata) fmt::print("meta {}: {}\n", k, v);
}

dkf::cli::RegisterCommand reg("model", [](CLI::App& app) {
  auto* model = app.add_subcommand("model", "Sequence-model files (RNN/LSTM/GRU): inspect, run");
  model->require_subcommand(1);

  auto args = std::make_shared<EvalArgs>();
  auto* ev = model->add_subcommand(
      "eval",
      "Run a model over a sequence, one step at a time: one CSV row per time step in, "
      "one row of outputs per step out (means, then stds for a Gaussian model)");
  ev->add_option("--model", args->model, "model file (docs/model-format.md)")->required();
  ev->add_option("--input", args->input, "CSV, one column per input feature, header optional")
      ->required();
  ev->add_option("--output", args->output, "CSV to write, with a header")->required();
  ev->callback([args] { eval(*args); });

  auto path = std::make_shared<std::string>();
  auto* in = model->add_subcommand(
      "info", "Print a model file's architecture and metadata (recurrent or conv net)");
  in->add_option("--model", *path, "model file")->required();
  in->callback([path] { info(*path); });
});

}  // namespace
}  // namespace cmd_model
