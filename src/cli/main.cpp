// dkf: GNSS/IMU integration with the extended and the deep Kalman filter.
#include <fmt/core.h>

#include <exception>

#include "cli/build_info.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"

namespace dkf::cli {
std::map<std::string, CommandSetup>& command_registry() {
  static std::map<std::string, CommandSetup> registry;
  return registry;
}
std::string& command_line() {
  static std::string line;
  return line;
}
}  // namespace dkf::cli

namespace {

/// A list option's captured default, "[]", says nothing in --help: shown as no default instead.
void drop_empty_list_defaults(CLI::App& app) {
  for (CLI::Option* o : app.get_options())
    if (o->get_default_str() == "[]") o->default_str("");
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    drop_empty_list_defaults(*sub);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dkf: strapdown INS, error-state EKF and the deep Kalman filter (Hosseinyalamdary 2018) for "
      "GNSS/IMU "
      "integration.\nRun 'dkf <command> --help' for the options of each command."};
  app.require_subcommand(1);
  // Every option's default in --help (the subcommands copy these settings when they are added).
  app.option_defaults()->always_capture_default();
  app.footer(
      "Exit status: 0 success (also --help, --version); 1 a failed run (an unexpected error); 2 a "
      "usage or input error (a command-line option, a configuration key, a data file); 3 a "
      "numerical failure (the solution stopped being finite). docs/configuration.md");
  for (int i = 0; i < argc; ++i) dkf::cli::command_line() += (i ? " " : "") + std::string(argv[i]);
  app.set_version_flag("--version", std::string("dkf ") + dkf::cli::kVersion);
  // Only the command named first on the command line is set up when there is one: all of them
  // (about 230 options) touched code and heap that one command's run never uses, 0.3 MB of its
  // peak RSS (docs/results/memory.md). Without one (dkf --help, --version, a mistyped name) all
  // are, for the listing and CLI11's messages.
  const auto& registry = dkf::cli::command_registry();
  const auto named = argc > 1 ? registry.find(argv[1]) : registry.end();
  if (named != registry.end())
    named->second(app);
  else
    for (const auto& [name, setup] : registry) setup(app);
  drop_empty_list_defaults(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own statuses (105, 109, ...) folded into the one for usage errors; --help and
    // --version keep 0.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const dkf::InputError& e) {
    fmt::print(stderr, "dkf: error: {}\n", e.what());
    return 2;
  } catch (const dkf::NumericalError& e) {
    fmt::print(stderr, "dkf: numerical failure: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dkf: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
