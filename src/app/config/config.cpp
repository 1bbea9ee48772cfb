#include "app/config/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "app/config/config_tree.hpp"
#include "app/config/motion_adapt_config.hpp"
#include "app/config/run_sections.hpp"
#include "common/error.hpp"
#include "io/common/text_reader.hpp"
#include "io/common/yaml_reader.hpp"
#include "io/formats/dkf_csv.hpp"
#include "io/formats/kfgins.hpp"

namespace dkf::app {

// The readers' primitives this layer builds on (io/).
using io::Location;
using io::parse_double;
using io::read_file;
using io::split_fields;
using io::YamlReader;

namespace fs = std::filesystem;

// The defaults are the library's option structs' (filter::EkfOptions, filter::FilterOptions, ...):
// one place, which the configuration only overrides.
RunConfig default_run_config() {
  return RunConfig{};
}

ConfigOverride parse_set_option(const std::string& text) {
  const std::string option = "--set " + text;
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(fmt::format("{}: expected section.key=value", option));
  ConfigOverride o{option, text.substr(0, eq), text.substr(eq + 1)};
  // Every part of the key a plain name: "filter..gate" or "filter.gate " would create a key no
  // parser reads, reported only as "unknown key" under a confusing name.
  std::size_t p = 0;
  while (true) {
    const std::size_t q = std::min(o.key.find('.', p), o.key.size());
    const std::string part = o.key.substr(p, q - p);
    if (part.empty() || part.find_first_of(" \t:[]{},#") != std::string::npos)
      throw InputError(
          fmt::format("{}: '{}' is not a key path of plain names separated by dots (section.key)",
                      option, o.key));
    if (q == o.key.size()) break;
    p = q + 1;
  }
  return o;
}

std::vector<ConfigOverride> parse_set_options(const std::vector<std::string>& texts) {
  std::vector<ConfigOverride> out;
  for (const std::string& t : texts) out.push_back(parse_set_option(t));
  return out;
}

ConfigTree load_config_tree(const std::string& yaml_text, const std::string& source_name,
                            const std::vector<ConfigOverride>& overrides) {
  ConfigTree t;
  try {
    t.root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(
        fmt::format("{}:{}: YAML syntax error: {}", source_name, e.mark.line + 1, e.msg));
  }
  for (const ConfigOverride& o : overrides) {
    YAML::Node value;
    try {
      value = o.literal ? YAML::Node(o.value) : YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      throw InputError(fmt::format("{}: the value is not YAML: {}", o.option, e.msg));
    }
    if (t.root.IsNull()) t.root = YAML::Node(YAML::NodeType::Map);
    if (!t.root.IsMap())
      throw InputError(fmt::format("{}: the top level of {} is not a mapping of sections", o.option,
                                   source_name));
    // Down the dotted path, creating the sections that are missing; reset() rebinds a node
    // (operator= would overwrite the node it refers to).
    YAML::Node cur;
    cur.reset(t.root);
    std::size_t p = 0;
    std::string walked;
    while (true) {
      const std::size_t q = o.key.find('.', p);
      const std::string part = o.key.substr(p, q == std::string::npos ? q : q - p);
      if (q == std::string::npos) {
        cur[part] = value;
        break;
      }
      walked += (walked.empty() ? "" : ".") + part;
      YAML::Node next = cur[part];
      if (!next.IsDefined() || next.IsNull()) {
        cur[part] = YAML::Node(YAML::NodeType::Map);
        next.reset(cur[part]);
      }
      if (!next.IsMap())
        throw InputError(fmt::format("{}: {} is not a section (a mapping of keys) in {}", o.option,
                                     walked, source_name));
      cur.reset(next);
      p = q + 1;
    }
    t.overridden.push_back({o.key, o.option});
  }
  return t;
}

RunConfig parse_run_config(const std::string& yaml_text, const std::string& source_name,
                           const std::vector<ConfigOverride>& overrides) {
  RunConfig c = default_run_config();
  c.source = source_name;
  ConfigTree tree = load_config_tree(yaml_text, source_name, overrides);
  const YAML::Node root = tree.root;
  if (root.IsNull()) return c;
  const YamlReader r(source_name, std::move(tree.overridden));
  r.require_map(root, "(top level)");
  r.check_keys(root, "",
               {"data", "imu", "filter", "outages", "study", "output", "deep", "align", "motion",
                "gnss_faults", "experimental", "motion_adapt"});

  // In this order: experimental: overrides filter:'s adapter keys, motion: takes filter:'s gap
  // limit, align: the lever arm.
  if (const auto d = root["data"]) parse_data_section(r, d, fs::path(source_name).parent_path(), c);
  if (const auto m = root["imu"]) parse_imu_section(r, m, c);
  if (const auto f = root["filter"]) parse_filter_section(r, f, c);
  if (const auto x = root["experimental"]) parse_experimental_section(r, x, c);
  if (const auto o = root["outages"]) parse_outages_section(r, o, c);
  if (const auto s = root["study"]) parse_study_section(r, s, c);
  if (const auto a = root["align"]) parse_align_section(r, a, c);
  c.align.lever_arm_b_m = c.run.filter.ekf.lever_arm_b_m;
  if (const auto g = root["gnss_faults"]) parse_gnss_faults_section(r, g, c);
  if (const auto m = root["motion"]) parse_motion_section(r, m, c);
  if (const auto a = root["motion_adapt"]) parse_motion_adapt(a, r, c.motion_adapt);
  if (const auto out = root["output"]) parse_output_section(r, out, c);
  return c;
}

RunConfig load_run_config(const std::filesystem::path& file,
                          const std::vector<ConfigOverride>& overrides) {
  return parse_run_config(read_file(file), file.string(), overrides);
}

RunConfig load_run_config_or_defaults(const std::filesystem::path& file,
                                      const std::vector<ConfigOverride>& overrides) {
  if (!file.empty()) return load_run_config(file, overrides);
  if (overrides.empty()) return default_run_config();
  RunConfig c = parse_run_config("", "the defaults", overrides);
  c.source.clear();
  return c;
}

std::vector<filter::Outage> parse_outage_list(const std::string& text,
                                              const std::string& option_name) {
  std::vector<filter::Outage> out;
  for (auto item : split_fields(text, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string_view::npos)
      throw InputError(fmt::format("{}: '{}' is not start_s:length_s", option_name, item));
    const Location loc{option_name, 0};
    const double s = parse_double(item.substr(0, colon), loc, "start_s");
    const double l = parse_double(item.substr(colon + 1), loc, "length_s");
    if (s < 0.0 || !(l > 0.0))
      throw InputError(
          fmt::format("{}: '{}': start must be >= 0 and length > 0", option_name, item));
    out.push_back({s, l});
  }
  if (out.empty()) throw InputError(fmt::format("{}: empty outage list", option_name));
  return out;
}

}  // namespace dkf::app
