#include "io/common/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <thread>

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

void AtomicFileWriter::sync() {
  if (!f_) throw std::logic_error("AtomicFileWriter::sync after commit");
  if (synced_) return;
  flush();
  // fsync before the rename, so that after a crash the new name never points at unwritten blocks.
  if (std::fflush(f_) != 0 || ::fsync(::fileno(f_)) != 0) {
    const int err = errno;
    std::fclose(f_);
    f_ = nullptr;
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    throw InputError(fmt::format("{}: write failed ({})", tmp_.string(), std::strerror(err)));
  }
  synced_ = true;
}

void AtomicFileWriter::commit() {
  if (!f_) throw std::logic_error("AtomicFileWriter::commit called twice");
  sync();
  const bool closed = std::fclose(f_) == 0;
  const int err = errno;
  f_ = nullptr;
  std::error_code ec;
  if (!closed) {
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

void sync_all(const std::vector<AtomicFileWriter*>& files) {
  std::vector<std::exception_ptr> errors(files.size());
  std::vector<std::thread> threads;
  threads.reserve(files.size());
  for (std::size_t i = 0; i < files.size(); ++i)
    threads.emplace_back([&files, &errors, i] {
      try {
        files[i]->sync();
      } catch (...) {
        errors[i] = std::current_exception();
      }
    });
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFileWriter w(path);
  w.buffer().assign(content);
  w.commit();
}

}  // namespace dkf::io
