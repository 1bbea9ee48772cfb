// The simulator's YAML: motion profiles (compiled into a trajectory) and simulation configurations.
#include "app/config/profile_reader.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only(
      [&] { (void)dkf::app::parse_motion_profile(text, "fuzz.yaml"); });
  // A profile named by file is looked up in an empty folder, so that inputs cannot reach real files
  // under a relative name.
  static const auto base = dkf::fuzz::write_temp("empty", "").parent_path() / "no-such-dir";
  dkf::fuzz::expect_input_error_only(
      [&] { (void)dkf::app::parse_sim_config(text, "fuzz.yaml", base); });
  return 0;
}
