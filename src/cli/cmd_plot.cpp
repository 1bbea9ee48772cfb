// dkf plot: figures of a results folder (PNG files beside its CSV files), drawn by the Python
// script installed with the program (src/cli/plot_results.py, installed to share/dkf; matplotlib).
#include <fmt/core.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "cli/build_info.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"

extern char** environ;

namespace cmd_plot {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string results;
  std::string out;
  std::string python = dkf::cli::kPlotPython;
};

/// The script: where the installation put it relative to this program (bin/../share/dkf: a CMake
/// install and a pip install alike), else in the source tree (the program in the build tree).
fs::path find_script() {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    candidates.push_back((exe.parent_path() / dkf::cli::kPlotScriptFromBinDir).lexically_normal());
  candidates.emplace_back(dkf::cli::kPlotScriptSource);
  std::string tried;
  for (const fs::path& p : candidates) {
    if (fs::is_regular_file(p, ec)) return p;
    tried += (tried.empty() ? "" : ", ") + p.string();
  }
  throw dkf::InputError(fmt::format(
      "plot: the plotting script plot_results.py is not installed (looked for {}); reinstall dkf",
      tried));
}

/// Runs argv[0] (searched on PATH when it has no slash) with the given arguments, its output on
/// ours; returns its exit status.
int run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);  // our lines before the script's
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (err != 0)
    throw dkf::InputError(fmt::format(
        "plot: cannot run the Python interpreter '{}' ({}); install python3-matplotlib (Debian), "
        "or name an interpreter that has matplotlib with --python",
        args[0], std::strerror(err)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw std::runtime_error(fmt::format("plot: waitpid: {}", std::strerror(errno)));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

dkf::cli::RegisterCommand reg("plot", [](CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Figures of a results folder (written by dkf ekf or dkf run) as PNG files in it: the track "
      "with the reference, the position error with its 3-sigma envelope, attitude, biases, the "
      "GNSS "
      "NIS, the outage error curves. Figures whose files are missing (no reference: no errors.csv) "
      "are skipped with a note. Runs a Python script with matplotlib.");
  cmd->add_option("results", o->results, "results folder")->required();
  cmd->add_option("-o,--out", o->out, "write the figures here instead (created)");
  cmd->add_option("--python", o->python,
                  "Python interpreter with matplotlib and NumPy (Debian: python3-matplotlib)")
      ->capture_default_str();
  cmd->callback([o]() {
    const fs::path dir(o->results);
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw dkf::InputError(fmt::format("plot: {} is not a folder", o->results));
    if (!fs::is_regular_file(dir / "solution.csv", ec))
      throw dkf::InputError(
          fmt::format("plot: {} is not a dkf results folder (it has no solution.csv; dkf ekf and "
                      "dkf run write one)",
                      o->results));
    std::vector<std::string> args = {o->python, find_script().string(), o->results};
    if (!o->out.empty()) {
      args.emplace_back("--out");
      args.push_back(o->out);
    }
    const int code = run(args);
    if (code != 0)
      throw std::runtime_error(
          fmt::format("plot: {} {} failed (exit status {})", args[0], args[1], code));
  });
});

}  // namespace
}  // namespace cmd_plot
