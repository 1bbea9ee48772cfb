// The deep: section of a configuration (parse_deep_config): split and model variants.
#include "app/config/deep_config.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::app::parse_deep_config(text, "fuzz.yaml"); });
  return 0;
}
