#pragma once
// Model files on disk: written atomically (a temporary file in the same directory, then rename),
// so that a crash mid-write never leaves a half model under the final name.
#include <filesystem>
#include <string>

#include "learn/conv_net.hpp"
#include "learn/sequence_model.hpp"
#include "learn/trainer.hpp"

namespace dkf::io {

/// Throws dkf::InputError naming the path when it cannot be written.
void write_model_file(const std::filesystem::path& path, const learn::SequenceModel<float>& model);
/// Throws dkf::InputError naming the path and what is wrong (missing, truncated, altered, ...).
learn::SequenceModel<float> read_model_file(const std::filesystem::path& path);

/// A convolutional network's model file (docs/model-format.md, kind conv_net).
void write_model_file(const std::filesystem::path& path, const learn::ConvNet<float>& net);
/// Throws dkf::InputError naming the path, also when the file holds a recurrent model.
learn::ConvNet<float> read_conv_net_file(const std::filesystem::path& path);
/// "recurrent" or "conv_net"; checks the magic, version and checksum.
std::string read_model_kind(const std::filesystem::path& path);

void write_trainer_state_file(const std::filesystem::path& path,
                              const learn::TrainerState<float>& state);
learn::TrainerState<float> read_trainer_state_file(const std::filesystem::path& path);

}  // namespace dkf::io
