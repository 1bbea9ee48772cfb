// The conv net kind of the model format: exact round trips, refusal of the other kind in both
// directions, and a clear error for damaged or inconsistent files.
#include <gtest/gtest.h>

#include <cstdio>

#include "common/error.hpp"
#include "learn/serialize.hpp"

using namespace dkf::learn;

namespace {

ConvNet<float> sample_net() {
  ConvNetSpec s;
  s.input_channels = 4;
  s.layers = {{6, 3, 1}, {5, 4, 3}};
  s.head_size = 3;
  s.dropout = 0.125;
  ConvNet<float> m(s, 21);
  m.input_normalizer.mean = Vec<float>::LinSpaced(4, -1, 1);
  m.input_normalizer.std = Vec<float>::LinSpaced(4, 0.5, 2);
  m.metadata["inputs"] = "wx,wy,wz,ax";
  m.metadata["training_data"] = "two\nlines";
  return m;
}

std::string message_of(std::string_view bytes) {
  try {
    deserialize_conv_net<float>(bytes, "net.dkf");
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

// The file with one header line replaced (the trailer recomputed, so only the change is wrong).
std::string with_line(const std::string& bytes, const std::string& key, const std::string& line) {
  std::string body = bytes.substr(0, bytes.size() - 15);
  const auto at = body.find("\n" + key + " ") + 1;
  body.replace(at, body.find('\n', at) - at, line);
  return reseal(body);
}

}  // namespace

TEST(ConvSerialize, RoundTripIsExact) {
  const auto m = sample_net();
  const std::string bytes = serialize(m);
  EXPECT_EQ(bytes.substr(0, 26), "dkf-model 1\nkind conv_net\n");
  const auto r = deserialize_conv_net<float>(bytes, "net.dkf");
  EXPECT_EQ(r.spec().input_channels, 4);
  ASSERT_EQ(r.spec().layers.size(), 2u);
  EXPECT_EQ(r.spec().layers[1].channels, 5);
  EXPECT_EQ(r.spec().layers[1].kernel, 4);
  EXPECT_EQ(r.spec().layers[1].dilation, 3);
  EXPECT_EQ(r.spec().head_size, 3);
  EXPECT_EQ(r.spec().dropout, 0.125);
  EXPECT_TRUE((r.parameters().array() == m.parameters().array()).all());
  EXPECT_EQ(r.input_normalizer.mean, m.input_normalizer.mean);
  EXPECT_EQ(r.input_normalizer.std, m.input_normalizer.std);
  EXPECT_EQ(r.metadata, m.metadata);
  EXPECT_EQ(serialize(r), bytes);
  EXPECT_EQ(model_kind(bytes, "net.dkf"), "conv_net");
  // Without a normalizer, and read in double.
  ConvNet<float> plain(ConvNetSpec{}, 3);
  const auto d = deserialize_conv_net<double>(serialize(plain), "plain.dkf");
  EXPECT_TRUE(d.input_normalizer.empty());
  EXPECT_TRUE((d.parameters().cast<float>().array() == plain.parameters().array()).all());
}

TEST(ConvSerialize, TheOtherKindIsRefusedNamingIt) {
  ModelSpec rs;
  rs.cell = CellType::Lstm;
  const std::string recurrent = serialize(SequenceModel<float>(rs, 1));
  EXPECT_EQ(model_kind(recurrent, "rnn.dkf"), "recurrent");
  const std::string m1 = message_of(recurrent);
  EXPECT_NE(m1.find("net.dkf: line 2: the file holds a recurrent model"), std::string::npos) << m1;
  try {
    deserialize<float>(serialize(sample_net()), "conv.dkf");
    ADD_FAILURE() << "a conv net file loaded as a recurrent model";
  } catch (const dkf::InputError& e) {
    const std::string m2 = e.what();
    EXPECT_NE(m2.find("conv.dkf: line 2: the file holds a 'conv_net' model"), std::string::npos)
        << m2;
  }
  // An explicit "kind recurrent" is read by the recurrent reader, refused by this one.
  const std::string body = recurrent.substr(0, recurrent.size() - 15);
  const std::string tagged = reseal("dkf-model 1\nkind recurrent\n" + body.substr(12));
  EXPECT_NO_THROW(deserialize<float>(tagged, "tagged.dkf"));
  EXPECT_NE(message_of(tagged).find("holds a 'recurrent' model"), std::string::npos)
      << message_of(tagged);
}

TEST(ConvSerialize, EveryTruncationFailsClearly) {
  const std::string bytes = serialize(sample_net());
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    const std::string m = message_of(bytes.substr(0, n));
    EXPECT_TRUE(m.find("truncated") != std::string::npos ||
                m.find("checksum mismatch") != std::string::npos ||
                m.find("not a dkf-model file") != std::string::npos)
        << n << ": " << m;
  }
}

TEST(ConvSerialize, AnAlteredByteFailsTheChecksum) {
  const std::string bytes = serialize(sample_net());
  for (std::size_t at : {std::size_t(20), bytes.size() / 2, bytes.size() - 20}) {
    std::string b = bytes;
    b[at] = char(b[at] ^ 0x10);
    EXPECT_NE(message_of(b).find("checksum mismatch"), std::string::npos) << at;
  }
}

TEST(ConvSerialize, MismatchedSizesAreNamed) {
  const std::string bytes = serialize(sample_net());
  auto expect = [](const std::string& b, const std::string& what) {
    const std::string m = message_of(b);
    EXPECT_NE(m.find(what), std::string::npos) << m;
    EXPECT_EQ(m.rfind("net.dkf: ", 0), 0u) << m;
  };
  // A smaller architecture than the payload: the parameter count disagrees.
  expect(with_line(bytes, "layers", "layers 6:3:1 5:3:3"), "parameters, the architecture has");
  // A larger one than the payload holds.
  expect(with_line(bytes, "layers", "layers 600:3:1 500:4:3"), "the header's sizes need more");
  expect(with_line(bytes, "input_normalizer", "input_normalizer 3"),
         "input_normalizer has 3 features, the net takes 4");
  expect(with_line(bytes, "parameters", "parameters 12 float32"), "the header declares 12");
  expect(with_line(bytes, "layers", "layers 6:3 5:4:3"), "channels:kernel:dilation");
  expect(with_line(bytes, "layers", "layers 6:3:0 5:4:3"), "needs an integer >= 1");
  expect(with_line(bytes, "dropout", "dropout 1.5"), "dropout must be in [0, 1)");
  expect(with_line(bytes, "dropout", "dropout lots"), "'dropout' needs a number");
  expect(with_line(bytes, "head_size", "colour blue"), "unknown key 'colour'");
  expect(with_line(bytes, "head_size", "meta x y"), "the header lacks one of");
  expect(with_line(bytes, "data", "data 12"), "payload is");
  // Few parameters, but streaming buffers of 300 x 60001 values.
  expect(with_line(with_line(bytes, "input_channels", "input_channels 300"), "layers",
                   "layers 6:3:30000 5:4:3"),
         "buffered values for streaming");
}
