#pragma once
// Typed access to a YAML document with errors that name the file, the line and the key.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace dkf::io {

/// A key the command line set (`--set section.key=value`, or an option that stands for one):
/// errors about it name the option, not a line of the file.
struct OverriddenKey {
  std::string key;     ///< "filter.innovation_gate_chi2"
  std::string option;  ///< "--set filter.innovation_gate_chi2=abc"
};

class YamlReader {
 public:
  explicit YamlReader(std::string source, std::vector<OverriddenKey> overridden = {})
      : source_(std::move(source)), overridden_(std::move(overridden)) {}

  [[noreturn]] void fail_at(const YAML::Node& n, const std::string& key,
                            const std::string& msg) const {
    // The key itself, an element of it ("outages.list start_s") or, for an unknown key, the
    // section it would create.
    const auto within = [](const std::string& a, const std::string& b) {
      return a == b || (a.size() > b.size() && a.compare(0, b.size(), b) == 0 &&
                        (a[b.size()] == '.' || a[b.size()] == ' '));
    };
    for (auto o = overridden_.rbegin(); o != overridden_.rend(); ++o)  // the last one set wins
      if (within(key, o->key) || within(o->key, key))
        throw InputError(fmt::format("{}: {}: {}", o->option, key, msg));
    const int line = n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
    if (line > 0) throw InputError(fmt::format("{}:{}: {}: {}", source_, line, key, msg));
    throw InputError(fmt::format("{}: {}: {}", source_, key, msg));
  }

  void require_map(const YAML::Node& n, const std::string& key) const {
    if (!n.IsMap()) fail_at(n, key, "expected a mapping of keys");
  }

  /// Rejects keys outside `allowed` in mapping n (a typo would otherwise silently keep a default).
  void check_keys(const YAML::Node& n, const std::string& prefix,
                  const std::set<std::string>& allowed) const {
    for (const auto& kv : n) {
      // A list or mapping used as a key ("[a]: 1") would make as<std::string>() throw a YAML
      // exception that no caller turns into an InputError (found by fuzzing).
      if (!kv.first.IsScalar()) fail_at(kv.first, prefix + "(key)", "a key must be a plain name");
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail_at(kv.first, prefix + k, fmt::format("unknown key (allowed here: {})", list));
      }
    }
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail_at(n, key, "expected a number");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail_at(n, key, "must be finite");
      return v;
    } catch (const YAML::BadConversion&) {
      fail_at(n, key, fmt::format("expected a number, got '{}'", n.Scalar()));
    }
  }
  double positive(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (!(v > 0.0)) fail_at(n, key, fmt::format("must be positive, got {}", v));
    return v;
  }
  double non_negative(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (v < 0.0) fail_at(n, key, fmt::format("must not be negative, got {}", v));
    return v;
  }
  /// A whole number in [lo, hi]: the bound keeps the caller's cast to an integer type defined (a
  /// double beyond the type's range, e.g. 1e300, cast to int is undefined behaviour; found by
  /// fuzzing).
  long long whole(const YAML::Node& n, const std::string& key, long long lo, long long hi) const {
    const double v = number(n, key);
    if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail_at(n, key,
              fmt::format("expected a whole number in [{}, {}], got {}", lo, hi, n.Scalar()));
    return static_cast<long long>(v);
  }
  /// A text that must be one of `allowed`; the message lists them.
  std::string one_of(const YAML::Node& n, const std::string& key,
                     const std::vector<std::string>& allowed) const {
    const std::string v = text(n, key);
    for (const auto& a : allowed)
      if (v == a) return v;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail_at(n, key, fmt::format("'{}' is not one of {}", v, list));
  }
  /// The position of the value in `allowed` (for enums listed in the same order).
  int index_of(const YAML::Node& n, const std::string& key,
               const std::vector<std::string>& allowed) const {
    const std::string v = one_of(n, key, allowed);
    return static_cast<int>(std::find(allowed.begin(), allowed.end(), v) - allowed.begin());
  }
  bool boolean(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<bool>();
    } catch (const YAML::BadConversion&) {
      fail_at(n, key, fmt::format("expected true or false, got '{}'", n.Scalar()));
    }
  }
  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail_at(n, key, "expected a string");
    return n.as<std::string>();
  }
  /// What vec3 accepts of each element.
  enum class Sign { kAny, kPositive, kNonNegative };
  /// A scalar (all three axes) or a list of three.
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key, Sign sign) const {
    const auto one = [&](const YAML::Node& e) {
      return sign == Sign::kPositive      ? positive(e, key)
             : sign == Sign::kNonNegative ? non_negative(e, key)
                                          : number(e, key);
    };
    Eigen::Vector3d v;
    if (n.IsScalar()) {
      v.setConstant(one(n));
    } else if (n.IsSequence() && n.size() == 3) {
      for (int i = 0; i < 3; ++i) v(i) = one(n[i]);
    } else {
      fail_at(n, key, "expected a number or a list of three numbers");
    }
    return v;
  }
  std::vector<double> list(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() == 0) fail_at(n, key, "expected a non-empty list of numbers");
    std::vector<double> v;
    for (const auto& e : n) v.push_back(positive(e, key));
    return v;
  }

 private:
  std::string source_;
  std::vector<OverriddenKey> overridden_;
};

}  // namespace dkf::io
