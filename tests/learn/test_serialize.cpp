// The model format: exact round trips, and a clear error for every kind of damaged file.
#include <gtest/gtest.h>

#include <cstdio>

#include "common/error.hpp"
#include "learn/serialize.hpp"
#include "test_helpers.hpp"

using namespace dkf::learn;

namespace {

SequenceModel<float> sample_model() {
  ModelSpec s;
  s.cell = CellType::Gru;
  s.input_size = 3;
  s.hidden_sizes = {5, 4};
  s.output_size = 2;
  s.loss = LossType::GaussianNll;
  s.output_mode = OutputMode::LastStep;
  SequenceModel<float> m(s, 17);
  m.input_normalizer.mean = Vec<float>::LinSpaced(3, -1, 1);
  m.input_normalizer.std = Vec<float>::LinSpaced(3, 0.5, 2);
  m.output_normalizer.mean = Vec<float>::LinSpaced(2, 3, 4);
  m.output_normalizer.std = Vec<float>::LinSpaced(2, 0.1, 0.2);
  m.metadata["inputs"] = "ax,ay,az";
  m.metadata["training_data"] = "line one\nline two with a \\ backslash";
  return m;
}

std::string message_of(std::string_view bytes) {
  try {
    deserialize<float>(bytes, "model.dkf");
  } catch (const dkf::InputError& e) {
    return e.what();
  }
  return "";
}

std::string reseal(std::string body) {
  char b[9];
  std::snprintf(b, sizeof b, "%08x", crc32(body));
  return body + "crc32 " + b + "\n";
}

}  // namespace

TEST(Serialize, Crc32MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);  // the CRC-32/ISO-HDLC check value
}

TEST(Serialize, RoundTripIsExact) {
  auto m = sample_model();
  const std::string bytes = serialize(m);
  auto r = deserialize<float>(bytes, "mem");
  EXPECT_EQ(r.spec().cell, CellType::Gru);
  EXPECT_EQ(r.spec().hidden_sizes, (std::vector<int>{5, 4}));
  EXPECT_EQ(r.spec().loss, LossType::GaussianNll);
  EXPECT_EQ(r.spec().output_mode, OutputMode::LastStep);
  EXPECT_TRUE((r.parameters().array() == m.parameters().array()).all());
  EXPECT_TRUE((r.input_normalizer.std.array() == m.input_normalizer.std.array()).all());
  EXPECT_TRUE((r.output_normalizer.mean.array() == m.output_normalizer.mean.array()).all());
  EXPECT_EQ(r.metadata, m.metadata);
  const Mat<float> X = dkf::learn::testing::random_matrix<float>(3, 12, 2);
  EXPECT_TRUE((r.predict(X, 4, 3).array() == m.predict(X, 4, 3).array()).all());
  EXPECT_EQ(serialize(r), bytes);
}

TEST(Serialize, EveryTruncationFailsClearly) {
  const std::string bytes = serialize(sample_model());
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    const std::string msg = message_of(bytes.substr(0, n));
    EXPECT_NE(msg.find("model.dkf: "), std::string::npos) << n;
    EXPECT_TRUE(msg.find("truncated") != std::string::npos ||
                msg.find("checksum") != std::string::npos ||
                msg.find("not a dkf-model") != std::string::npos)
        << "length " << n << ": " << msg;
  }
}

TEST(Serialize, AnAlteredByteFailsTheChecksum) {
  std::string bytes = serialize(sample_model());
  for (std::size_t at : {std::size_t(20), bytes.size() / 2, bytes.size() - 20}) {
    std::string b = bytes;
    b[at] = char(b[at] ^ 0x10);
    EXPECT_NE(message_of(b).find("checksum mismatch"), std::string::npos) << at;
  }
}

TEST(Serialize, NamesTheProblem) {
  EXPECT_NE(message_of("hello world\n").find("not a dkf-model file"), std::string::npos);
  EXPECT_NE(message_of(reseal("dkf-model 9\ndata 0\n")).find("format version 9 is newer"),
            std::string::npos);
  const std::string bad_key = reseal("dkf-model 1\ncell lstm\ncolour blue\ndata 0\n");
  EXPECT_NE(message_of(bad_key).find("model.dkf: line 3: unknown key 'colour'"), std::string::npos)
      << message_of(bad_key);
  const std::string bad_cell = reseal("dkf-model 1\ncell transformer\ndata 0\n");
  EXPECT_NE(message_of(bad_cell).find("line 2: unknown cell type 'transformer'"), std::string::npos)
      << message_of(bad_cell);
  // A header that promises more parameters than the payload holds.
  std::string b = serialize(sample_model());
  const auto body = b.substr(0, b.size() - 15);
  const auto cut = body.substr(0, body.size() - 8);
  const auto data_at = cut.rfind("data ");
  const std::string shorter = cut.substr(0, data_at) + "data " +
                              std::to_string(cut.size() - cut.find('\n', data_at) - 1) + "\n" +
                              cut.substr(cut.find('\n', data_at) + 1);
  EXPECT_NE(message_of(reseal(shorter)).find("the header's sizes need"), std::string::npos)
      << message_of(reseal(shorter));
}

TEST(Serialize, TrainerStateRoundTripIsExact) {
  TrainerState<float> s;
  s.next_epoch = 7;
  s.optimizer_steps = 1234;
  s.optimizer_m = Vec<float>::LinSpaced(5, -1, 1);
  s.optimizer_v = Vec<float>::LinSpaced(5, 0, 1e-3f);
  s.best_parameters = Vec<float>::LinSpaced(5, 2, 3);
  s.best_val_loss = 0.1234567890123;
  s.best_epoch = 5;
  s.epochs_since_best = 1;
  const auto r = deserialize_trainer_state<float>(serialize_trainer_state(s), "state");
  EXPECT_EQ(r.next_epoch, 7);
  EXPECT_EQ(r.optimizer_steps, 1234);
  EXPECT_EQ(r.best_val_loss, s.best_val_loss);
  EXPECT_EQ(r.best_epoch, 5);
  EXPECT_TRUE((r.optimizer_v.array() == s.optimizer_v.array()).all());
  EXPECT_TRUE((r.best_parameters.array() == s.best_parameters.array()).all());
}
