// The deep EKF: training the modelling step (as `dkf train`), model files, and the deep EKF run
// (as `dkf run`).
#include <fmt/core.h>
#include <fmt/ranges.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>

#include "app/data/load_dataset.hpp"
#include "bindings.hpp"
#include "common/error.hpp"
#include "dkf/learned_step.hpp"
#include "dkf/training.hpp"
#include "dkf/training_data.hpp"
#include "io/model/model_file.hpp"
#include "pipeline/job.hpp"

namespace dkf::python {

namespace {

using ModelPtr = std::shared_ptr<const learn::SequenceModel<float>>;

/// A trained modelling step with what the filter needs to use it (read back from the metadata,
/// as `dkf run` does).
struct Model {
  ModelPtr net;
  deep::FeatureOptions features;
  int sequence_length = 0;

  explicit Model(ModelPtr m) : net(std::move(m)) {
    features = deep::features_from_metadata(*net, sequence_length);
  }
};

Model load_model(const std::filesystem::path& path) {
  py::gil_scoped_release nogil;
  return Model(std::make_shared<const learn::SequenceModel<float>>(io::read_model_file(path)));
}

/// What train() returns besides the model.
struct Training {
  py::object model;
  py::dict history;
  int best_epoch = -1;
  double best_val_loss = 0.0, seconds = 0.0;
  bool stopped_early = false;
  std::size_t train_windows = 0, val_windows = 0;
  std::string variant;
};

const deep::Variant& pick_variant(const Config& cfg, const std::optional<std::string>& name) {
  if (cfg.deep.variants.empty())
    throw InputError("train: the configuration has no deep variant (use dkf.load_config)");
  if (!name) return cfg.deep.variants.front();
  for (const auto& v : cfg.deep.variants)
    if (v.name == *name) return v;
  throw InputError(
      fmt::format("train: variant '{}' is not a variant of {}", *name,
                  cfg.run.source.empty() ? "the configuration" : cfg.run.source.string()));
}

py::dict epoch_dict(const learn::EpochReport& e) {
  py::dict d;
  d["epoch"] = e.epoch;
  d["epochs"] = e.epochs;
  d["train_loss"] = e.train_loss;
  d["val_loss"] = e.val_loss;
  d["learning_rate"] = e.learning_rate;
  d["elapsed_s"] = e.elapsed_s;
  d["remaining_s"] = e.remaining_s;
  d["best"] = e.best;
  return d;
}

Training train(const Config& cfg, const py::object& datasets,
               const std::optional<std::string>& variant, std::optional<double> until_s,
               int threads, const std::optional<std::function<void(py::dict)>>& progress) {
  std::vector<std::shared_ptr<Dataset>> sets;
  if (datasets.is_none()) {
    py::gil_scoped_release nogil;
    sets.push_back(std::make_shared<Dataset>(app::load_dataset(cfg.run)));
  } else if (py::isinstance<Dataset>(datasets)) {
    sets.push_back(datasets.cast<std::shared_ptr<Dataset>>());
  } else {
    sets = datasets.cast<std::vector<std::shared_ptr<Dataset>>>();
  }
  if (sets.empty()) throw InputError("train: datasets: no data set given");
  const deep::Variant& v = pick_variant(cfg, variant);
  deep::ModelOptions mo = v.model;
  mo.trainer.threads = std::max(mo.trainer.threads, threads);

  deep::TrainHooks hooks;
  if (progress) {
    // Called between epochs on this thread: it takes the GIL back for the Python callable, whose
    // exception (e.g. to stop early) ends the training and reaches the caller.
    hooks.on_progress = [&progress](const learn::EpochReport& e) {
      py::gil_scoped_acquire gil;
      (*progress)(epoch_dict(e));
    };
  }
  deep::TrainOutcome out;
  {
    py::gil_scoped_release nogil;
    std::vector<const Dataset*> raw;
    for (const auto& ds : sets) raw.push_back(ds.get());
    const deep::TrainingData td = deep::collect_training_data(
        raw, cfg.run.run, v.features, cfg.deep.split.validation_fraction, until_s.value_or(-1.0));
    out = deep::train_model(td.train, td.val, v.features, mo, hooks);
    out.model->metadata["training_data"] = td.description();
    out.model->metadata["variant"] = v.name;
  }
  Training t;
  t.model = py::cast(Model(out.model));
  const auto& h = out.history.history;
  std::vector<double> epoch, train_loss, val_loss, lr;
  for (const auto& e : h) {
    epoch.push_back(e.epoch);
    train_loss.push_back(e.train_loss);
    val_loss.push_back(e.val_loss);
    lr.push_back(e.learning_rate);
  }
  const auto column = [](const std::vector<double>& x) {
    auto a = new_column(x.size());
    std::copy(x.begin(), x.end(), a.mutable_data());
    return a;
  };
  t.history["epoch"] = column(epoch);
  t.history["train_loss"] = column(train_loss);
  t.history["val_loss"] = column(val_loss);
  t.history["learning_rate"] = column(lr);
  t.best_epoch = out.history.best_epoch;
  t.best_val_loss = out.history.best_val_loss;
  t.stopped_early = out.history.stopped_early;
  t.seconds = out.seconds;
  t.train_windows = out.train_windows;
  t.val_windows = out.val_windows;
  t.variant = v.name;
  return t;
}

py::object run_deep(const std::shared_ptr<const Dataset>& ds, const Config& cfg, const Model& model,
                    const OutageList& outages, std::optional<bool> study) {
  const ModelPtr net = model.net;
  const deep::FeatureOptions f = model.features;
  const int T = model.sequence_length;
  return run_filter(
      ds, cfg, outages, study,
      [net, f, T]() { return std::make_unique<deep::LearnedStep>(net, f, T); }, "deep EKF");
}

}  // namespace

void init_deep(py::module_& m) {
  py::class_<Model>(m, "Model",
                    "A trained modelling step of the deep EKF (a recurrent network and the "
                    "features it was trained on). dkf.load_model reads one; dkf.train makes one.")
      .def_property_readonly(
          "cell", [](const Model& x) { return std::string(learn::to_string(x.net->spec().cell)); },
          "rnn | lstm | gru")
      .def_property_readonly("hidden_sizes",
                             [](const Model& x) { return x.net->spec().hidden_sizes; })
      .def_property_readonly("input_size", [](const Model& x) { return x.net->spec().input_size; })
      .def_property_readonly("output_size",
                             [](const Model& x) { return x.net->spec().output_size; })
      .def_property_readonly("parameter_count",
                             [](const Model& x) { return x.net->parameter_count(); })
      .def_readonly("sequence_length", &Model::sequence_length, "T: GNSS epochs per window")
      .def_property_readonly(
          "metadata", [](const Model& x) { return x.net->metadata; },
          "The model file's key/value metadata (features, training data, variant, ...).")
      .def(
          "save",
          [](const Model& x, const std::filesystem::path& path) {
            py::gil_scoped_release nogil;
            io::write_model_file(path, *x.net);
          },
          py::arg("path"), "Writes the model file (atomically) that `dkf run --model` reads.")
      .def("__repr__", [](const Model& x) {
        return fmt::format("<dkf.Model {} {} T={} ({} parameters)>",
                           learn::to_string(x.net->spec().cell),
                           fmt::join(x.net->spec().hidden_sizes, "x"), x.sequence_length,
                           x.net->parameter_count());
      });

  m.def("load_model", &load_model, py::arg("path"),
        "Reads a model file written by `dkf train` or Model.save. Raises dkf.InputError naming "
        "the path and what is wrong.");

  py::class_<Training>(m, "Training", "The outcome of dkf.train.")
      .def_readonly("model", &Training::model, "the trained dkf.Model (best validation epoch)")
      .def_readonly("history", &Training::history,
                    "per epoch: arrays epoch, train_loss, val_loss, learning_rate")
      .def_readonly("best_epoch", &Training::best_epoch)
      .def_readonly("best_val_loss", &Training::best_val_loss)
      .def_readonly("stopped_early", &Training::stopped_early)
      .def_readonly("seconds", &Training::seconds, "training wall time, s")
      .def_readonly("train_windows", &Training::train_windows)
      .def_readonly("val_windows", &Training::val_windows)
      .def_readonly("variant", &Training::variant)
      .def("__repr__", [](const Training& t) {
        return fmt::format(
            "<dkf.Training variant '{}': {} windows, best validation loss {:.4g} at "
            "epoch {}, {:.1f} s>",
            t.variant, t.train_windows, t.best_val_loss, t.best_epoch, t.seconds);
      });

  m.def("train", &train, py::arg("config"), py::arg("datasets") = py::none(), py::kw_only(),
        py::arg("variant") = py::none(), py::arg("until_s") = py::none(), py::arg("threads") = 1,
        py::arg("progress") = py::none(),
        "Trains the deep EKF's modelling step as `dkf train` does: the EKF runs with GNSS "
        "throughout over each data set, the network learns its posterior error states (the last "
        "validation_fraction of each set validates).\n"
        "config: a RunConfig with a deep: section (dkf.load_config). datasets: a Dataset or a "
        "list of them (default: the configuration's data). variant: a name in config.variants "
        "(default: the first). until_s: train only on t < until_s. threads: training threads. "
        "progress: called with a dict per epoch (epoch, train_loss, val_loss, ...); an exception "
        "it raises stops the training. Returns a dkf.Training.");

  m.def("run_deep", &run_deep, py::arg("dataset"), py::arg("config"), py::arg("model"),
        py::kw_only(), py::arg("outages") = py::none(), py::arg("study") = py::none(),
        "Runs the deep EKF (as `dkf run`): the EKF with the trained modelling step replacing its "
        "prior during GNSS outages. Arguments and result as run_ekf; model: a dkf.Model.");
  m.def(
      "run_deep",
      [](const std::shared_ptr<const Dataset>& ds, const Config& cfg,
         const std::filesystem::path& model, const OutageList& outages, std::optional<bool> study) {
        return run_deep(ds, cfg, load_model(model), outages, study);
      },
      py::arg("dataset"), py::arg("config"), py::arg("model"), py::kw_only(),
      py::arg("outages") = py::none(), py::arg("study") = py::none(),
      "The same with the path of a model file.");
}

}  // namespace dkf::python
