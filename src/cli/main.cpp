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

int main(int argc, char** argv) {
  CLI::App app{
      "dkf: strapdown INS, error-state EKF and the deep Kalman filter (Hosseinyalamdary 2018) for "
      "GNSS/IMU "
      "integration.\nRun 'dkf <command> --help' for the options of each command."};
  app.require_subcommand(1);
  for (int i = 0; i < argc; ++i) dkf::cli::command_line() += (i ? " " : "") + std::string(argv[i]);
  app.set_version_flag("--version", std::string("dkf ") + dkf::cli::kVersion);
  for (const auto& [name, setup] : dkf::cli::command_registry()) setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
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
