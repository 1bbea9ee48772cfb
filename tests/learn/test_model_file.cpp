// Model files on disk: atomic replacement and errors that name the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "io/model_file.hpp"

using namespace dkf;

TEST(ModelFile, WritesAtomicallyAndReadsBack) {
  const auto dir = std::filesystem::temp_directory_path() / "dkf_model_file_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "m.dkf";
  learn::ModelSpec s;
  s.input_size = 2;
  s.hidden_sizes = {3};
  s.output_size = 1;
  learn::SequenceModel<float> m(s, 4);
  io::write_model_file(path, m);
  m.metadata["version"] = "two";
  io::write_model_file(path, m);  // replaces the old file
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename(), "m.dkf") << "a temporary file was left behind";
  const auto r = io::read_model_file(path);
  EXPECT_EQ(r.metadata.at("version"), "two");
  EXPECT_TRUE((r.parameters().array() == m.parameters().array()).all());

  // Truncate the file on disk: the error names it.
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 3);
  try {
    io::read_model_file(path);
    ADD_FAILURE() << "a truncated file loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::read_model_file(dir / "missing.dkf"), InputError);
  std::filesystem::remove_all(dir);
}
