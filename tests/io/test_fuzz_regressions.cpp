// Inputs found by fuzzing (fuzz/, scripts/fuzz.sh; docs/robustness.md) that made a parser fail with
// something other than dkf::InputError: each must now be rejected with a clear InputError. Before
// the fixes, every one of these escaped as a YAML exception, std::bad_alloc or undefined behaviour.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "app/config/config.hpp"
#include "app/config/deep_config.hpp"
#include "app/config/profile_reader.hpp"
#include "learn/serialize.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::expect_input_error;

namespace {

/// Appends a valid trailer, so that the header parser (not the checksum) sees the bytes.
std::string sealed(std::string body) {
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", learn::crc32(body));
  return body + "crc32 " + crc + "\n";
}

}  // namespace

// yaml-cpp gives a list or mapping used as a key as a non-scalar node; as<std::string>() on it
// threw YAML::TypedBadConversion out of the key check.
TEST(FuzzRegressions, RunConfigKeyThatIsAList) {
  expect_input_error([] { app::parse_run_config("[a]: 1\n", "c.yaml"); },
                     {"c.yaml:1", "plain name"});
  expect_input_error([] { app::parse_run_config("data:\n  {x: 1}: 2\n", "c.yaml"); },
                     {"c.yaml:2", "data."});
}

TEST(FuzzRegressions, DeepConfigKeyThatIsAList) {
  expect_input_error([] { app::parse_deep_config("deep:\n  [preset]: fast\n", "d.yaml"); },
                     {"d.yaml:2", "deep."});
}

TEST(FuzzRegressions, ProfileKeyOrSegmentTypeThatIsAList) {
  expect_input_error([] { app::parse_motion_profile("? [name]\n: p\n", "p.yaml"); },
                     {"p.yaml:1", "plain name"});
  expect_input_error(
      [] {
        app::parse_motion_profile(
            "name: p\nstart: {lat_deg: 48, lon_deg: 8, h_m: 100, yaw_deg: 0, speed_mps: "
            "0}\nsegments:\n  - [x]: 1\n",
            "p.yaml");
      },
      {"p.yaml:4", "segments"});
}

// A model header whose sizes (with a valid checksum) imply trillions of parameters: the model used
// to be built before the payload was compared with the header, so reading a 300-byte file tried to
// allocate 32 TB (std::bad_alloc, or AddressSanitizer's allocation-size-too-big).
TEST(FuzzRegressions, ModelHeaderWithHugeSizesIsRejectedBeforeAllocating) {
  const std::string body =
      "dkf-model 1\ncell lstm\ninput_size 1000000\nhidden_sizes 1000000\noutput_size "
      "1\ninput_normalizer 0\n"
      "output_normalizer 0\nparameters 1 float32\ndata 4\nabcd";
  expect_input_error([&] { learn::deserialize<float>(sealed(body), "m.dkf"); },
                     {"m.dkf", "payload"});
  const std::string too_wide =
      "dkf-model 1\ncell rnn\ninput_size 99999999999\nhidden_sizes 1\noutput_size "
      "1\ninput_normalizer 0\n"
      "output_normalizer 0\nparameters 1 float32\ndata 4\nabcd";
  expect_input_error([&] { learn::deserialize<float>(sealed(too_wide), "m.dkf"); },
                     {"m.dkf", "line 3", "input_size"});
}

// Trainer-state sizes near 2^62: (nm + nv + nb) * 4 overflowed (undefined behaviour) to a small
// number that matched the payload, and the reader then tried to allocate 2^62 values.
TEST(FuzzRegressions, TrainerStateSizesThatOverflowAreRejected) {
  const std::string body =
      "dkf-trainer-state 1\nscalar float32\nsizes 4611686018427387904 0 0\ndata 0\n";
  expect_input_error([&] { learn::deserialize_trainer_state<float>(sealed(body), "s.state"); },
                     {"s.state", "payload size"});
}

// A count far beyond int's range was cast to int (undefined behaviour: UBSan's
// float-cast-overflow).
TEST(FuzzRegressions, RunConfigCountBeyondIntRange) {
  expect_input_error([] { app::parse_run_config("study: {per_length: 1e300}\n", "c.yaml"); },
                     {"c.yaml:1", "study.per_length", "whole number"});
}

// Counts and sizes of the deep: section beyond int's (or uint64's) range were cast (undefined
// behaviour, UBSan float-cast-overflow in the deep_config fuzz target).
TEST(FuzzRegressions, DeepConfigCountsBeyondIntRange) {
  expect_input_error(
      [] { app::parse_deep_config("deep:\n  split:\n    outages_per_length: 1e300\n", "d.yaml"); },
      {"d.yaml:3", "deep.split.outages_per_length", "whole number"});
  expect_input_error(
      [] { app::parse_deep_config("deep:\n  split:\n    em_iterations: 1e300\n", "d.yaml"); },
      {"d.yaml:3", "deep.split.em_iterations"});
  expect_input_error(
      [] { app::parse_deep_config("deep:\n  variants:\n    - {hidden: [8, 1e300]}\n", "d.yaml"); },
      {"d.yaml:3", "hidden", "whole number"});
  expect_input_error(
      [] { app::parse_deep_config("deep:\n  variants:\n    - {seed: 1e300}\n", "d.yaml"); },
      {"d.yaml:3", "seed"});
  expect_input_error(
      [] { app::parse_deep_config("deep:\n  variants:\n    - {patience: 1e300}\n", "d.yaml"); },
      {"d.yaml:3", "patience"});
  expect_input_error(
      [] { app::parse_deep_config("deep:\n  variants:\n    - {epochs: 1e300}\n", "d.yaml"); },
      {"d.yaml:3", "epochs", "whole number"});
}
