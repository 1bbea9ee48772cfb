#pragma once
// Shared by the libFuzzer targets. A parser may reject any input, but only with dkf::InputError
// (the error the CLI turns into a message and exit status 2); every other exception escapes the
// target, so that libFuzzer reports it as a crash together with sanitizer findings, hangs and
// out-of-memory.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "common/error.hpp"

namespace dkf::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

template <class F>
void expect_input_error_only(F&& f) {
  try {
    f();
  } catch (const dkf::InputError&) {
    // A clear rejection is the expected outcome for most inputs.
  }
}

/// Readers that take a path get the input through a file private to this process (one per name, so
/// that parallel fuzzing jobs do not read each other's inputs).
inline std::filesystem::path write_temp(std::string_view name, std::string_view bytes) {
  // Removed when the fuzzer exits normally (libFuzzer calls exit(), which runs static destructors).
  struct Dir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("dkf-fuzz-" + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  const auto p = dir.path / std::string(name);
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p;
}

}  // namespace dkf::fuzz
