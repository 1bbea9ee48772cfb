// The deep: section of a configuration (parse_deep_config): split and model variants.
#include "fuzz_common.hpp"
#include "io/config/deep_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::parse_deep_config(text, "fuzz.yaml"); });
  return 0;
}
