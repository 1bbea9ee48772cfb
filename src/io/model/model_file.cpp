#include "io/model/model_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "io/common/atomic_file.hpp"
#include "io/common/text_reader.hpp"
#include "learn/serialize.hpp"

namespace dkf::io {

void write_model_file(const std::filesystem::path& path, const learn::SequenceModel<float>& m) {
  write_file_atomic(path, learn::serialize(m));
}

learn::SequenceModel<float> read_model_file(const std::filesystem::path& path) {
  return learn::deserialize<float>(read_file(path), path.string());
}

void write_model_file(const std::filesystem::path& path, const learn::ConvNet<float>& net) {
  write_file_atomic(path, learn::serialize(net));
}

learn::ConvNet<float> read_conv_net_file(const std::filesystem::path& path) {
  return learn::deserialize_conv_net<float>(read_file(path), path.string());
}

std::string read_model_kind(const std::filesystem::path& path) {
  return learn::model_kind(read_file(path), path.string());
}

void write_trainer_state_file(const std::filesystem::path& path,
                              const learn::TrainerState<float>& s) {
  write_file_atomic(path, learn::serialize_trainer_state(s));
}

learn::TrainerState<float> read_trainer_state_file(const std::filesystem::path& path) {
  return learn::deserialize_trainer_state<float>(read_file(path), path.string());
}

}  // namespace dkf::io
