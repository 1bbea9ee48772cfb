#include "io/common/staged_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>

#include "common/error.hpp"

namespace dkf::io {

namespace fs = std::filesystem;

namespace {

// dir without a trailing separator ("out/" -> "out"), so that its name and parent are meaningful.
fs::path normalized(const fs::path& dir) {
  fs::path p = dir.lexically_normal();
  if (!p.has_filename()) p = p.parent_path();
  return p;
}

// ".<name>.tmp<pid>" of a process that is gone (killed while writing): safe to remove.
bool is_stale_temp(const std::string& file_name, const std::string& prefix) {
  if (file_name.rfind(prefix, 0) != 0) return false;
  const std::string_view digits = std::string_view(file_name).substr(prefix.size());
  long pid = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
  if (ec != std::errc() || pid <= 0) return false;
  const std::string_view rest(end, digits.data() + digits.size() - end);
  if (!rest.empty() && rest != ".old") return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace

StagedFolder::StagedFolder(fs::path dir, std::vector<std::string> owned_names)
    : dir_(normalized(dir)), owned_(std::move(owned_names)) {
  std::error_code ec;
  // A link to a folder: replace the folder it points at, not the link.
  if (fs::is_symlink(dir_, ec)) dir_ = fs::canonical(dir_, ec);
  const std::string name = dir_.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw InputError(
        fmt::format("{}: give the results folder by name (e.g. results/run1), not as '.' or '..'",
                    dir.string()));
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError(fmt::format("{}: exists and is not a folder", dir_.string()));
  const fs::path parent = dir_.has_parent_path() ? dir_.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec)
    throw InputError(fmt::format("{}: cannot create folder: {}", parent.string(), ec.message()));
  // Temporary folders of earlier runs that were killed (the name is ours, the process is gone).
  const std::string stale_prefix = "." + name + ".tmp";
  for (const auto& e : fs::directory_iterator(parent, ec))
    if (is_stale_temp(e.path().filename().string(), stale_prefix)) fs::remove_all(e.path(), ec);
  tmp_ = parent / fmt::format(".{}.tmp{}", name, ::getpid());
  fs::remove_all(tmp_, ec);
  if (!fs::create_directory(tmp_, ec) || ec)
    throw InputError(fmt::format("{}: cannot create the temporary results folder {}: {}",
                                 dir_.string(), tmp_.string(), ec.message()));
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void StagedFolder::commit() {
  if (committed_) throw std::logic_error("StagedFolder::commit called twice");
  std::error_code ec;
  const bool had_old = fs::is_directory(dir_, ec);
  if (had_old) {
    // Keep what is not ours: hard links where the file system allows, else copies.
    for (const auto& e : fs::directory_iterator(dir_, ec)) {
      const std::string n = e.path().filename().string();
      if (std::find(owned_.begin(), owned_.end(), n) != owned_.end()) continue;
      if (n.find(".tmp") != std::string::npos && e.is_regular_file()) continue;  // stale temp file
      const fs::path to = tmp_ / n;
      if (fs::exists(to)) continue;  // written by this run
      std::error_code lec;
      if (e.is_regular_file()) fs::create_hard_link(e.path(), to, lec);
      if (!e.is_regular_file() || lec) {
        fs::copy(e.path(), to, fs::copy_options::recursive | fs::copy_options::copy_symlinks, lec);
        if (lec)
          throw InputError(fmt::format("{}: cannot keep {} in the new results folder: {}",
                                       dir_.string(), n, lec.message()));
      }
    }
    if (::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
      const int err = errno;
      if (err != EINVAL && err != ENOSYS)
        throw InputError(fmt::format("{}: cannot replace it with the new results ({})",
                                     dir_.string(), std::strerror(err)));
      // A file system without the exchange: two renames (a kill between them leaves the old
      // folder under the temporary name and none at dir: the one moment this is not atomic).
      const fs::path old = tmp_.string() + ".old";
      fs::rename(dir_, old, ec);
      if (ec)
        throw InputError(
            fmt::format("{}: cannot move the old results aside: {}", dir_.string(), ec.message()));
      fs::rename(tmp_, dir_, ec);
      if (ec) {
        std::error_code back;
        fs::rename(old, dir_, back);
        throw InputError(fmt::format("{}: cannot move the new results into place: {}",
                                     dir_.string(), ec.message()));
      }
      fs::remove_all(old, ec);
    } else {
      fs::remove_all(tmp_, ec);  // now the old folder
    }
  } else {
    fs::rename(tmp_, dir_, ec);
    if (ec)
      throw InputError(fmt::format("{}: cannot move the new results into place: {}", dir_.string(),
                                   ec.message()));
  }
  committed_ = true;
}

}  // namespace dkf::io
