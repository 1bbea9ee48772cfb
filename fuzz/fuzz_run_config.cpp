// The YAML run configuration (parse_run_config): YAML syntax, key checks, typed values.
#include "app/config/config.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::app::parse_run_config(text, "fuzz.yaml"); });
  return 0;
}
