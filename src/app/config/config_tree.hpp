#pragma once
// The YAML tree of a configuration with the command line's `--set` overrides applied, shared by the
// run and the deep sections' parsers so that an override passes the same checks as the file.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "app/config/config.hpp"
#include "io/common/yaml_reader.hpp"

namespace dkf::app {

struct ConfigTree {
  YAML::Node root;  ///< null for an empty text without overrides
  /// The keys the overrides set, for YamlReader's messages.
  std::vector<io::OverriddenKey> overridden;
};

/// Parses the text (a syntax error names the file and line) and sets each override's key in it,
/// creating the sections it needs; an override that cannot be applied is an error naming it.
ConfigTree load_config_tree(const std::string& yaml_text, const std::string& source_name,
                            const std::vector<ConfigOverride>& overrides);

}  // namespace dkf::app
