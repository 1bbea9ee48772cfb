#include "io/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/error.hpp"

namespace dkf::io {

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (path_.has_parent_path()) {
    std::filesystem::create_directories(path_.parent_path(), ec);
    if (ec)
      throw InputError(
          fmt::format("{}: cannot create folder: {}", path_.parent_path().string(), ec.message()));
  }
  tmp_ = path_.string() + fmt::format(".tmp{}", ::getpid());
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_)
    throw InputError(
        fmt::format("{}: cannot be opened for writing ({})", tmp_.string(), std::strerror(errno)));
  buf_.reserve(kChunkBytes + 4096);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!f_) return;
  std::fclose(f_);
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

void AtomicFileWriter::flush() {
  if (std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
    throw InputError(fmt::format("{}: write failed ({})", tmp_.string(), std::strerror(errno)));
  buf_.clear();
}

void AtomicFileWriter::commit() {
  if (!f_) throw std::logic_error("AtomicFileWriter::commit called twice");
  flush();
  // fsync before the rename, so that after a crash the new name never points at unwritten blocks.
  const bool ok = std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
  const int err = errno;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  std::error_code ec;
  if (!ok || !closed) {
    std::filesystem::remove(tmp_, ec);
    throw InputError(fmt::format("{}: write failed ({})", tmp_.string(), std::strerror(err)));
  }
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) {
    std::filesystem::remove(tmp_, ec);
    throw InputError(
        fmt::format("{}: cannot rename the temporary file into place", path_.string()));
  }
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFileWriter w(path);
  w.buffer().assign(content);
  w.commit();
}

}  // namespace dkf::io
