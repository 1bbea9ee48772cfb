#pragma once
// Subcommand registry: each cmd_<name>.cpp registers itself, so adding a command touches no other
// file.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace dkf::cli {

using CommandSetup = std::function<void(CLI::App& root)>;

/// By command name, so that `dkf --help` lists them in that order whatever order the files'
/// static initialisers run in (it differs between unity and ordinary builds).
std::map<std::string, CommandSetup>& command_registry();

/// The command line as typed (recorded in result files so a run can be repeated).
std::string& command_line();

/// Prints what was done to a data set after reading it (Dataset::notes), indented.
template <class DatasetT>
void print_notes(const DatasetT& ds) {
  for (const auto& n : ds.notes) std::printf("  %s\n", n.c_str());
}

/// `dkf motion tune` (cmd_motion_tune.cpp), added under `dkf motion`.
void add_motion_tune(CLI::App* motion);

/// Number checks for options. CLI11's NonNegativeNumber and PositiveNumber print the largest double
/// as the range's end in their message; these say in words what the option needs.
inline CLI::Validator number_check(bool zero_allowed) {
  return CLI::Validator(
      [zero_allowed](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
          return "'" + s + "' is not a finite number";
        if (zero_allowed ? v >= 0.0 : v > 0.0) return "";
        return std::string(zero_allowed ? "must be 0 or more" : "must be more than 0") + ", got " +
               s;
      },
      zero_allowed ? "NUMBER >= 0" : "NUMBER > 0");
}
inline const CLI::Validator kNonNegative = number_check(true);
inline const CLI::Validator kPositive = number_check(false);

/// `--set section.key=value`, repeatable: any key of the YAML configuration
/// (docs/configuration.md), applied to the file's tree before it is checked, so an override passes
/// the same checks and its errors name it.
inline CLI::Option* add_set_option(CLI::App* cmd, std::vector<std::string>& sets) {
  return cmd
      ->add_option("--set", sets,
                   "set a configuration key before the file is checked: section.key=value, the "
                   "value YAML (e.g. filter.innovation_gate_chi2=0, "
                   "'filter.lever_arm_m=[0,0.1,0]', experimental.gnss_gm_sigma_m=0.2); "
                   "repeatable, a later one wins; every key: docs/configuration.md")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

struct RegisterCommand {
  RegisterCommand(const std::string& name, CommandSetup setup) {
    if (!command_registry().emplace(name, std::move(setup)).second)
      throw std::logic_error("dkf: command '" + name + "' registered twice");
  }
};

}  // namespace dkf::cli
