#pragma once
// Subcommand registry: each cmd_<name>.cpp registers itself, so adding a command touches no other
// file.
#include <CLI/CLI.hpp>
#include <cstdio>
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

struct RegisterCommand {
  RegisterCommand(const std::string& name, CommandSetup setup) {
    if (!command_registry().emplace(name, std::move(setup)).second)
      throw std::logic_error("dkf: command '" + name + "' registered twice");
  }
};

}  // namespace dkf::cli
