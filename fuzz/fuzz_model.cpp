// The model file format (learn::deserialize, deserialize_conv_net, model_kind). Raw inputs
// mostly stop at the CRC check, so each input is also tried with its trailer recomputed: that
// reaches the header and payload parsers.
#include <fmt/format.h>

#include "fuzz_common.hpp"
#include "learn/serialize.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view raw = dkf::fuzz::as_text(data, size);
  dkf::fuzz::expect_input_error_only(
      [&] { (void)dkf::learn::deserialize<float>(raw, "fuzz.dkf"); });
  std::string body(raw);
  if (const auto at = body.rfind("crc32 "); at != std::string::npos) body.resize(at);
  body += fmt::format("crc32 {:08x}\n", dkf::learn::crc32(body));
  dkf::fuzz::expect_input_error_only(
      [&] { (void)dkf::learn::deserialize<float>(body, "fuzz.dkf"); });
  dkf::fuzz::expect_input_error_only(
      [&] { (void)dkf::learn::deserialize_conv_net<float>(body, "fuzz.dkf"); });
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::learn::model_kind(body, "fuzz.dkf"); });
  dkf::fuzz::expect_input_error_only(
      [&] { (void)dkf::learn::deserialize_trainer_state<float>(body, "fuzz.state"); });
  return 0;
}
