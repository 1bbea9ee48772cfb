// Model files on disk: atomic replacement and errors that name the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "io/model/model_file.hpp"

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

TEST(ModelFile, ConvNetRoundTripAndKindChecks) {
  const auto dir = std::filesystem::temp_directory_path() / "dkf_conv_model_file_test";
  std::filesystem::create_directories(dir);
  const auto conv_path = dir / "conv.dkf", rnn_path = dir / "rnn.dkf";
  learn::ConvNet<float> net(learn::ConvNetSpec{}, 2);
  net.input_normalizer.set_identity(6);
  net.metadata["outputs"] = "sigma_lat_mps,sigma_up_mps";
  io::write_model_file(conv_path, net);
  io::write_model_file(rnn_path, learn::SequenceModel<float>(learn::ModelSpec{}, 1));
  EXPECT_EQ(io::read_model_kind(conv_path), "conv_net");
  EXPECT_EQ(io::read_model_kind(rnn_path), "recurrent");
  const auto r = io::read_conv_net_file(conv_path);
  EXPECT_TRUE((r.parameters().array() == net.parameters().array()).all());
  EXPECT_EQ(r.metadata, net.metadata);
  auto message = [](auto&& load) {
    try {
      load();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const auto m1 = message([&] { io::read_conv_net_file(rnn_path); });
  EXPECT_NE(m1.find(rnn_path.string()), std::string::npos) << m1;
  EXPECT_NE(m1.find("recurrent"), std::string::npos) << m1;
  const auto m2 = message([&] { io::read_model_file(conv_path); });
  EXPECT_NE(m2.find(conv_path.string()), std::string::npos) << m2;
  EXPECT_NE(m2.find("conv_net"), std::string::npos) << m2;
  std::filesystem::remove_all(dir);
}
