#include "app/config/deep_config.hpp"

#include "app/config/config_tree.hpp"
#include "io/common/text_reader.hpp"
#include "io/common/yaml_reader.hpp"

namespace dkf::app {

// The readers' primitives this layer builds on (io/).
using io::read_file;
using io::YamlReader;

deep::Variant preset_variant(const std::string& preset) {
  deep::Variant v;
  auto& m = v.model;
  if (preset == "paper") {
    // Section 3: one latent layer of 3000 nodes, mini-batches of 800, SGD at 0.05 with Torch's
    // decay 5e-3.
    v.name = "paper";
    m.cell = learn::CellType::Rnn;
    m.hidden_sizes = {3000};
    m.sequence_length = 10;
    m.trainer.batch_size = 800;
    m.trainer.optimizer.type = learn::OptimizerType::Sgd;
    m.trainer.optimizer.learning_rate = 0.05;
    m.trainer.optimizer.lr_decay = 5e-3;
    m.trainer.epochs = 30;
    m.trainer.patience = 0;
  } else if (preset == "fast") {
    v.name = "fast";
    m.cell = learn::CellType::Lstm;
    m.hidden_sizes = {32};
    m.sequence_length = 10;
    m.trainer.batch_size = 64;
    m.trainer.optimizer.type = learn::OptimizerType::Adam;
    m.trainer.optimizer.learning_rate = 3e-3;
    m.trainer.optimizer.lr_decay = 0.0;
    m.trainer.epochs = 40;
    m.trainer.patience = 8;
    m.trainer.clip_norm = 1.0;
    // Chosen on the validation drive 2011_10_03_drive_0027
    // (config/experiments/dkf_0027_10hz_validation.yaml): modelling the position corrections only
    // was the one output set that did not make outages worse.
    v.features.outputs = deep::Outputs::kPos3;
  } else {
    throw InputError("unknown preset '" + preset + "' (fast or paper)");
  }
  m.trainer.seed = 1;
  return v;
}

namespace {

deep::Variant parse_variant(const YAML::Node& n, const YamlReader& r, const std::string& preset,
                            std::size_t index) {
  const std::string k = "deep.variants[" + std::to_string(index) + "].";
  r.require_map(n, k);
  r.check_keys(n, k, {"name",      "preset",        "cell",     "hidden",    "sequence_length",
                      "loss",      "inputs",        "target",   "outputs",   "targets_from",
                      "optimizer", "learning_rate", "lr_decay", "momentum",  "batch_size",
                      "epochs",    "patience",      "seed",     "clip_norm", "threads"});
  deep::Variant v = preset_variant(n["preset"] ? r.text(n["preset"], k + "preset") : preset);
  auto& m = v.model;
  auto& t = m.trainer;
  auto whole = [&](const char* key) {
    const double x = r.positive(n[key], k + key);
    // The bound keeps the cast defined (1e300 cast to int is undefined behaviour; fuzzing).
    if (x != std::floor(x) || x > 1e9)
      r.fail_at(n[key], k + key, "must be a whole number up to 1e9");
    return static_cast<int>(x);
  };
  try {
    if (n["cell"]) m.cell = learn::parse_cell(r.text(n["cell"], k + "cell"), k + "cell");
    if (n["loss"]) m.loss = learn::parse_loss(r.text(n["loss"], k + "loss"), k + "loss");
  } catch (const InputError& e) {
    r.fail_at(n["cell"] ? n["cell"] : n["loss"], k + (n["cell"] ? "cell" : "loss"), e.what());
  }
  if (n["hidden"]) {
    m.hidden_sizes.clear();
    r.list(n["hidden"], k + "hidden");  // a non-empty list of positive numbers
    for (const auto& e : n["hidden"])
      m.hidden_sizes.push_back(static_cast<int>(r.whole(e, k + "hidden", 1, 1 << 20)));
  }
  if (n["sequence_length"]) m.sequence_length = whole("sequence_length");
  if (n["inputs"]) {
    const std::string s = r.text(n["inputs"], k + "inputs");
    if (s == "errors")
      v.features.inputs = deep::Inputs::kErrors;
    else if (s == "errors+imu")
      v.features.inputs = deep::Inputs::kErrorsImuNav;
    else
      r.fail_at(n["inputs"], k + "inputs", "'" + s + "' is not errors or errors+imu");
  }
  if (n["target"]) {
    const std::string s = r.text(n["target"], k + "target");
    if (s == "absolute")
      v.features.target = deep::Target::kAbsolute;
    else if (s == "increment")
      v.features.target = deep::Target::kIncrement;
    else
      r.fail_at(n["target"], k + "target", "'" + s + "' is not absolute or increment");
  }
  if (n["outputs"]) {
    const std::string s = r.text(n["outputs"], k + "outputs");
    if (s == "pos3")
      v.features.outputs = deep::Outputs::kPos3;
    else if (s == "posvel6")
      v.features.outputs = deep::Outputs::kPosVel6;
    else if (s == "nav9")
      v.features.outputs = deep::Outputs::kNav9;
    else if (s == "all15")
      v.features.outputs = deep::Outputs::kAll15;
    else
      r.fail_at(n["outputs"], k + "outputs", "'" + s + "' is not pos3, posvel6, nav9 or all15");
  }
  if (n["targets_from"]) {
    const std::string s = r.text(n["targets_from"], k + "targets_from");
    if (s == "filter")
      v.features.targets_from = deep::TargetSource::kFilter;
    else if (s == "smoother")
      v.features.targets_from = deep::TargetSource::kSmoother;
    else
      r.fail_at(n["targets_from"], k + "targets_from", "'" + s + "' is not filter or smoother");
  }
  if (n["optimizer"]) {
    const std::string s = r.text(n["optimizer"], k + "optimizer");
    if (s == "sgd")
      t.optimizer.type = learn::OptimizerType::Sgd;
    else if (s == "adam")
      t.optimizer.type = learn::OptimizerType::Adam;
    else
      r.fail_at(n["optimizer"], k + "optimizer", "'" + s + "' is not sgd or adam");
  }
  if (n["learning_rate"])
    t.optimizer.learning_rate = r.positive(n["learning_rate"], k + "learning_rate");
  if (n["lr_decay"]) t.optimizer.lr_decay = r.non_negative(n["lr_decay"], k + "lr_decay");
  if (n["momentum"]) t.optimizer.momentum = r.non_negative(n["momentum"], k + "momentum");
  if (n["batch_size"]) t.batch_size = whole("batch_size");
  if (n["epochs"]) t.epochs = whole("epochs");
  if (n["patience"])
    t.patience = static_cast<int>(r.whole(n["patience"], k + "patience", 0, 1000000000));
  if (n["seed"])
    t.seed = static_cast<std::uint64_t>(r.whole(n["seed"], k + "seed", 0, 9000000000000000LL));
  if (n["clip_norm"]) t.clip_norm = r.non_negative(n["clip_norm"], k + "clip_norm");
  if (n["threads"]) t.threads = whole("threads");
  v.name = n["name"] ? r.text(n["name"], k + "name") : v.name + "_" + std::to_string(index);
  return v;
}

}  // namespace

DeepConfig parse_deep_config(const std::string& yaml_text, const std::string& source_name,
                             const std::vector<ConfigOverride>& overrides) {
  DeepConfig c;
  ConfigTree tree = load_config_tree(yaml_text, source_name, overrides);
  const YAML::Node root = tree.root;
  const YamlReader r(source_name, std::move(tree.overridden));
  const YAML::Node d = root.IsMap() ? root["deep"] : YAML::Node();
  std::string preset = "fast";
  if (d) {
    r.require_map(d, "deep");
    r.check_keys(d, "deep.", {"preset", "split", "variants"});
    if (d["preset"]) preset = r.text(d["preset"], "deep.preset");
    preset_variant(preset);  // validates the name
    if (const auto s = d["split"]) {
      r.require_map(s, "deep.split");
      r.check_keys(s, "deep.split.",
                   {"train_fraction", "validation_fraction", "outage_lengths_s",
                    "outages_per_length", "test_margin_s", "em_iterations"});
      if (s["train_fraction"]) {
        c.split.train_fraction = r.positive(s["train_fraction"], "deep.split.train_fraction");
        if (c.split.train_fraction >= 1.0)
          r.fail_at(s["train_fraction"], "deep.split.train_fraction", "must be below 1");
      }
      if (s["validation_fraction"]) {
        c.split.validation_fraction =
            r.non_negative(s["validation_fraction"], "deep.split.validation_fraction");
        if (c.split.validation_fraction >= 1.0)
          r.fail_at(s["validation_fraction"], "deep.split.validation_fraction", "must be below 1");
      }
      if (s["outage_lengths_s"])
        c.split.outage_lengths_s = r.list(s["outage_lengths_s"], "deep.split.outage_lengths_s");
      if (s["outages_per_length"])
        c.split.outages_per_length = static_cast<int>(
            r.whole(s["outages_per_length"], "deep.split.outages_per_length", 1, 1000000));
      if (s["em_iterations"])
        c.split.em_iterations =
            static_cast<int>(r.whole(s["em_iterations"], "deep.split.em_iterations", 0, 1000000));
      if (s["test_margin_s"])
        c.split.test_margin_s = r.non_negative(s["test_margin_s"], "deep.split.test_margin_s");
    }
    if (const auto vs = d["variants"]) {
      if (!vs.IsSequence() || vs.size() == 0)
        r.fail_at(vs, "deep.variants", "expected a non-empty list of variants");
      for (std::size_t i = 0; i < vs.size(); ++i)
        c.variants.push_back(parse_variant(vs[i], r, preset, i));
    }
  }
  if (c.variants.empty()) c.variants.push_back(preset_variant(preset));
  return c;
}

DeepConfig load_deep_config(const std::filesystem::path& file,
                            const std::vector<ConfigOverride>& overrides) {
  return parse_deep_config(read_file(file), file.string(), overrides);
}

}  // namespace dkf::app
