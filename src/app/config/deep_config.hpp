#pragma once
// The `deep:` section of a configuration (docs/dkf.md): the train/test split and the modelling-step
// variants.
#include <string>
#include <vector>

#include "app/config/config.hpp"
#include "dkf/deep_job.hpp"

namespace dkf::app {

struct DeepConfig {
  deep::SplitOptions split;
  std::vector<deep::Variant> variants;
};

/// Preset defaults of a variant: "fast" (the default) or "paper" (one layer of 3000, batch 800, SGD
/// with learning rate 0.05 and Torch's decay 5e-3).
deep::Variant preset_variant(const std::string& preset);

/// Parses the deep: section of the YAML text (the rest is parse_run_config's). A missing section
/// gives the fast preset's single LSTM variant.
DeepConfig parse_deep_config(const std::string& yaml_text, const std::string& source_name,
                             const std::vector<ConfigOverride>& overrides = {});
DeepConfig load_deep_config(const std::filesystem::path& file,
                            const std::vector<ConfigOverride>& overrides = {});

}  // namespace dkf::app
