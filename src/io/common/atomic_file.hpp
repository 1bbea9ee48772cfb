#pragma once
// Output files are written under a temporary name in the same folder and renamed into place, so a
// run that is killed halfway leaves the previous file intact (rename is atomic within a file
// system).
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace dkf::io {

/// Writes content to path atomically; creates the parent folder. Throws InputError naming the path.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// The same for a file written piece by piece: rows are appended to buffer() and written out
/// whenever it holds a chunk (so memory stays bounded whatever the file's length); commit()
/// flushes, syncs and renames the temporary file into place. Destroyed without commit() (an
/// exception, an early return), it removes the temporary file and leaves the old one.
class AtomicFileWriter {
 public:
  // 16 KB: a results folder has about a dozen files open at once, each buffer touched to its full
  // size (64 KB was 0.55 MB more of the whole run's peak RSS; the larger writes were not faster:
  // docs/results/memory.md).
  static constexpr std::size_t kChunkBytes = 1 << 14;

  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::string& buffer() { return buf_; }
  /// Writes the buffer out when it holds at least a chunk; call after each row.
  void maybe_flush() {
    if (buf_.size() >= kChunkBytes) flush();
  }
  void commit();
  /// The slow part of commit() on its own: writes out the buffer and syncs the file to disk
  /// (several files may sync at once on their own threads: sync_all); commit() then only renames.
  /// Nothing may be appended after it.
  void sync();
  const std::filesystem::path& path() const { return path_; }

 private:
  void flush();
  std::filesystem::path path_, tmp_;
  std::FILE* f_ = nullptr;
  std::string buf_;
  bool synced_ = false;
};

/// sync() of each file, all at once (one thread each): the file system commits concurrent syncs
/// together, where one after the other each waits for its own (about 10 ms each here). Rethrows
/// the first failure after all have finished.
void sync_all(const std::vector<AtomicFileWriter*>& files);

}  // namespace dkf::io
