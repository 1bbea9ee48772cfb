#include "io/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "common/error.hpp"

namespace dkf::io {

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec)
      throw InputError(
          fmt::format("{}: cannot create folder: {}", path.parent_path().string(), ec.message()));
  }
  const std::filesystem::path tmp = path.string() + fmt::format(".tmp{}", ::getpid());
  {
    // fsync before the rename, so that after a crash the new name never points at unwritten blocks.
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f)
      throw InputError(
          fmt::format("{}: cannot be opened for writing ({})", tmp.string(), std::strerror(errno)));
    const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() &&
                    std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    const int err = errno;
    if (std::fclose(f) != 0 || !ok) {
      std::filesystem::remove(tmp, ec);
      throw InputError(fmt::format("{}: write failed ({})", tmp.string(), std::strerror(err)));
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(fmt::format("{}: cannot rename the temporary file into place", path.string()));
  }
}

}  // namespace dkf::io
