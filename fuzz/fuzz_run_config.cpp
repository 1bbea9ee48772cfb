// The YAML run configuration (parse_run_config): YAML syntax, key checks, typed values.
#include "fuzz_common.hpp"
#include "io/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::parse_run_config(text, "fuzz.yaml"); });
  return 0;
}
