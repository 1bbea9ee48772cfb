#pragma once
// Output files are written under a temporary name in the same folder and renamed into place, so a
// run that is killed halfway leaves the previous file intact (rename is atomic within a file
// system).
#include <filesystem>
#include <string_view>

namespace dkf::io {

/// Writes content to path atomically; creates the parent folder. Throws InputError naming the path.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace dkf::io
