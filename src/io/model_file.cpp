#include "io/model_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "learn/serialize.hpp"

namespace dkf::io {

void write_file_atomically(const std::filesystem::path& path, const std::string& bytes) {
  // Same directory as the target: rename() is only atomic within one file system.
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw InputError(path.string() + ": cannot write (" + std::strerror(errno) + ")");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() &&
                  std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw InputError(path.string() + ": cannot write (" + std::strerror(err) + ")");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path.string() + ": cannot move the new file into place (" + ec.message() +
                     ")");
  }
}

std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": read error");
  return ss.str();
}

void write_model_file(const std::filesystem::path& path, const learn::SequenceModel<float>& m) {
  write_file_atomically(path, learn::serialize(m));
}

learn::SequenceModel<float> read_model_file(const std::filesystem::path& path) {
  return learn::deserialize<float>(read_whole_file(path), path.string());
}

void write_trainer_state_file(const std::filesystem::path& path,
                              const learn::TrainerState<float>& s) {
  write_file_atomically(path, learn::serialize_trainer_state(s));
}

learn::TrainerState<float> read_trainer_state_file(const std::filesystem::path& path) {
  return learn::deserialize_trainer_state<float>(read_whole_file(path), path.string());
}

}  // namespace dkf::io
