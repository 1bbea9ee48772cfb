#pragma once
// A results folder replaced as a whole: the files are written into a temporary sibling folder
// (".<name>.tmp<pid>" beside it) and commit() swaps it with the old folder in one atomic step
// (Linux renameat2 RENAME_EXCHANGE; a plain rename when there was none), then removes the old one.
// A run killed before commit() leaves the old folder exactly as it was (and a stale temporary
// sibling, which the next run to the same folder removes); one killed after leaves the new folder.
//
// Files in the old folder that the writer does not own (plots from tools/plot_results.py, notes a
// user put there) are kept: commit() links (or copies) them into the new folder before the swap.
// Files the writer owns (owned_names) are never carried over, so an earlier run's outage_study.csv
// does not survive a run without a study.
#include <filesystem>
#include <string>
#include <vector>

namespace dkf::io {

class StagedFolder {
 public:
  /// Creates the temporary sibling of dir (and dir's parent). Throws InputError naming dir when dir
  /// is a file or the sibling cannot be created.
  StagedFolder(std::filesystem::path dir, std::vector<std::string> owned_names);
  /// Without commit(): removes the temporary folder; dir is untouched.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where to write the files.
  const std::filesystem::path& path() const { return tmp_; }
  void commit();

 private:
  std::filesystem::path dir_, tmp_;
  std::vector<std::string> owned_;
  bool committed_ = false;
};

}  // namespace dkf::io
