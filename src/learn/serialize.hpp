#pragma once
// The dkf model format (docs/model-format.md): a text header describing the architecture,
// normalization and metadata, a little-endian float32 payload, and a CRC-32 trailer. Works on bytes
// only; reading and writing files is the io layer's job.
#include <string>
#include <string_view>

#include "learn/conv_net.hpp"
#include "learn/sequence_model.hpp"
#include "learn/trainer.hpp"

namespace dkf::learn {

inline constexpr int kModelFormatVersion = 1;

/// Throws std::invalid_argument for a metadata key that is empty or contains white space.
template <class S>
std::string serialize(const SequenceModel<S>& model);

/// Throws dkf::InputError naming `source_name`, the line, and what is wrong, for a file that is
/// not a dkf model, is of a newer version, is truncated, or fails its checksum.
template <class S = float>
SequenceModel<S> deserialize(std::string_view bytes, std::string_view source_name);

/// A convolutional network (ConvNet) in the same container: header line "kind conv_net" first,
/// then its own keys (docs/model-format.md). Throws std::invalid_argument for a bad metadata key.
template <class S>
std::string serialize(const ConvNet<S>& net);

/// As deserialize(); also refuses a file that holds a recurrent model, naming the kind it holds
/// (and deserialize() refuses a conv net file the same way).
template <class S = float>
ConvNet<S> deserialize_conv_net(std::string_view bytes, std::string_view source_name);

/// The kind of model a dkf-model file holds: "recurrent" or "conv_net". Checks the magic, the
/// version and the checksum (InputError naming `source_name`) but not the rest of the header.
std::string model_kind(std::string_view bytes, std::string_view source_name);

/// The trainer's resumable state, in its own scalar width, so that a resumed run is exact.
template <class S>
std::string serialize_trainer_state(const TrainerState<S>& state);
template <class S>
TrainerState<S> deserialize_trainer_state(std::string_view bytes, std::string_view source_name);

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of the bytes.
std::uint32_t crc32(std::string_view bytes);

}  // namespace dkf::learn
