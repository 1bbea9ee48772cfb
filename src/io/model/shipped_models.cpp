#include "io/model/shipped_models.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdlib>
#include <system_error>

#include "common/error.hpp"

namespace dkf::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kShippedModelExtension = ".dkfm";

bool is_bare_name(const fs::path& p) {
  const std::string s = p.string();
  return !s.empty() && !p.has_parent_path() && !p.has_extension() && s != "." && s != "..";
}

}  // namespace

std::vector<fs::path> shipped_model_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("DKF_MODELS_DIR"); env && *env) dirs.emplace_back(env);
  // Relative to the program, so that an installed tree can be moved (as `dkf plot` finds its
  // script).
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path() / DKF_MODELS_FROM_BINDIR).lexically_normal());
  dirs.emplace_back(DKF_MODELS_SOURCE_DIR);
  return dirs;
}

std::vector<std::string> shipped_model_names() {
  std::vector<std::string> names;
  for (const fs::path& d : shipped_model_dirs()) {
    std::error_code ec;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == kShippedModelExtension)
        names.push_back(it->path().stem().string());
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

fs::path resolve_motion_model(const fs::path& name_or_path) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec) || !is_bare_name(name_or_path)) return name_or_path;
  std::string searched;
  for (const fs::path& d : shipped_model_dirs()) {
    const fs::path p = d / (name_or_path.string() + kShippedModelExtension);
    if (fs::is_regular_file(p, ec)) return p;
    searched += (searched.empty() ? "" : ", ") + d.string();
  }
  const std::vector<std::string> names = shipped_model_names();
  throw InputError(fmt::format(
      "motion model '{}': no such file, nor a shipped model (shipped: {}; looked in {}): give a "
      "path to a model from 'dkf motion train' or one of the shipped names",
      name_or_path.string(),
      names.empty() ? "none found" : fmt::format("{}", fmt::join(names, ", ")), searched));
}

}  // namespace dkf::io
