#include "learn/serialize.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/error.hpp"

namespace dkf::learn {

std::uint32_t crc32(std::string_view bytes) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) c = table[(c ^ b) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

namespace {

constexpr std::size_t kTrailer = 15;  // "crc32 " + 8 hex digits + "\n"

// ---- little-endian payload ----
template <class S>
void put(std::string& out, const Vec<S>& v, bool f64) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (f64) {
      const auto u = std::bit_cast<std::uint64_t>(double(v[i]));
      for (int k = 0; k < 8; ++k) out.push_back(char((u >> (8 * k)) & 0xFF));
    } else {
      const auto u = std::bit_cast<std::uint32_t>(float(v[i]));
      for (int k = 0; k < 4; ++k) out.push_back(char((u >> (8 * k)) & 0xFF));
    }
  }
}

template <class S>
Vec<S> take(std::string_view& in, Eigen::Index n, bool f64) {
  Vec<S> v(n);
  const std::size_t w = f64 ? 8 : 4;
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint64_t u = 0;
    for (std::size_t k = 0; k < w; ++k) u |= std::uint64_t((unsigned char)in[k]) << (8 * k);
    in.remove_prefix(w);
    v[i] = f64 ? S(std::bit_cast<double>(u)) : S(std::bit_cast<float>(std::uint32_t(u)));
  }
  return v;
}

std::string escape(std::string_view s) {
  std::string o;
  for (char c : s) {
    if (c == '\\')
      o += "\\\\";
    else if (c == '\n')
      o += "\\n";
    else
      o += c;
  }
  return o;
}

std::string hex32(std::uint32_t v) {
  char b[9];
  std::snprintf(b, sizeof b, "%08x", v);
  return b;
}

std::string seal(std::string body) {
  body += "crc32 " + hex32(crc32(body)) + "\n";
  return body;
}

/// Reads the header lines of a sealed container after checking magic, version and checksum.
class Reader {
 public:
  Reader(std::string_view bytes, std::string_view source, std::string_view magic) : src_(source) {
    const std::string m = std::string(magic) + " ";
    if (bytes.substr(0, m.size()) != m)
      fail("not a " + std::string(magic) + " file (it does not start with '" + m + "')");
    const auto eol = bytes.find('\n');
    if (eol == std::string_view::npos) fail("truncated: the first line never ends");
    int version = 0;
    const auto vs = bytes.substr(m.size(), eol - m.size());
    if (std::from_chars(vs.data(), vs.data() + vs.size(), version).ec != std::errc{} || version < 1)
      fail("line 1: bad format version '" + std::string(vs) + "'");
    if (version > kModelFormatVersion)
      fail("format version " + std::to_string(version) + " is newer than this build reads (" +
           std::to_string(kModelFormatVersion) + ")");
    if (bytes.size() < kTrailer + eol || bytes.substr(bytes.size() - kTrailer, 6) != "crc32 " ||
        bytes.back() != '\n')
      fail("truncated: the checksum trailer at the end of the file is missing");
    const auto stored = bytes.substr(bytes.size() - kTrailer + 6, 8);
    const auto body = bytes.substr(0, bytes.size() - kTrailer);
    if (hex32(crc32(body)) != stored)
      fail("checksum mismatch (stored " + std::string(stored) + ", computed " + hex32(crc32(body)) +
           "): the file is corrupted or was altered");
    rest_ = body.substr(eol + 1);
    line_ = 1;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(std::string(src_) + ": " + what);
  }
  [[noreturn]] void fail_line(const std::string& what) const {
    fail("line " + std::to_string(line_) + ": " + what);
  }

  /// Next header line split into key and the rest; false at the "data" line.
  bool next(std::string& key, std::string& value) {
    const auto eol = rest_.find('\n');
    if (eol == std::string_view::npos) fail("truncated: the header has no 'data' line");
    std::string_view l = rest_.substr(0, eol);
    rest_.remove_prefix(eol + 1);
    ++line_;
    const auto sp = l.find(' ');
    key = std::string(l.substr(0, sp));
    value = sp == std::string_view::npos ? std::string() : std::string(l.substr(sp + 1));
    return key != "data";
  }

  long long integer(const std::string& v, const std::string& key, long long lo = 0) const {
    long long x = 0;
    auto r = std::from_chars(v.data(), v.data() + v.size(), x);
    if (r.ec != std::errc{} || r.ptr != v.data() + v.size() || x < lo)
      fail_line("'" + key + "' needs an integer >= " + std::to_string(lo) + ", got '" + v + "'");
    return x;
  }
  /// A layer or feature size: bounded so that the size arithmetic below cannot overflow and a
  /// corrupted header cannot ask for an absurd model (found by fuzzing: a header of huge sizes with
  /// a valid CRC).
  int size(const std::string& v, const std::string& key) const {
    const long long x = integer(v, key, 1);
    if (x > kMaxSize)
      fail_line("'" + key + "' = " + v + " is larger than " + std::to_string(kMaxSize));
    return int(x);
  }
  static constexpr long long kMaxSize = 1 << 20;
  std::size_t remaining() const { return rest_.size(); }

  std::string_view payload(long long declared) {
    if (std::size_t(declared) != rest_.size())
      fail("payload is " + std::to_string(rest_.size()) + " bytes, the header declares " +
           std::to_string(declared));
    return rest_;
  }
  int line() const { return line_; }

 private:
  std::string_view src_, rest_;
  int line_ = 0;
};

std::string unescape(const std::string& s) {
  std::string o;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      o += s[i + 1] == 'n' ? '\n' : s[i + 1];
      ++i;
    } else {
      o += s[i];
    }
  }
  return o;
}

}  // namespace

template <class S>
std::string serialize(const SequenceModel<S>& m) {
  const auto& s = m.spec();
  std::ostringstream h;
  h << "dkf-model " << kModelFormatVersion << "\n";
  h << "cell " << to_string(s.cell) << "\n";
  h << "input_size " << s.input_size << "\n";
  h << "hidden_sizes";
  for (int x : s.hidden_sizes) h << ' ' << x;
  h << "\noutput_size " << s.output_size << "\n";
  h << "loss " << to_string(s.loss) << "\n";
  h << "output_mode " << to_string(s.output_mode) << "\n";
  h << "input_normalizer " << m.input_normalizer.size() << "\n";
  h << "output_normalizer " << m.output_normalizer.size() << "\n";
  for (const auto& [k, v] : m.metadata) {
    if (k.empty() || k.find_first_of(" \t\n\r") != std::string::npos)
      throw std::invalid_argument("model metadata key '" + k + "' is empty or has white space");
    h << "meta " << k << ' ' << escape(v) << "\n";
  }
  h << "parameters " << m.parameter_count() << " float32\n";
  std::string payload;
  put(payload, m.parameters(), false);
  for (const auto* n : {&m.input_normalizer, &m.output_normalizer}) {
    put(payload, n->mean, false);
    put(payload, n->std, false);
  }
  h << "data " << payload.size() << "\n";
  return seal(h.str() + payload);
}

template <class S>
SequenceModel<S> deserialize(std::string_view bytes, std::string_view source) {
  Reader r(bytes, source, "dkf-model");
  ModelSpec spec;
  spec.hidden_sizes.clear();
  long long nin = -1, nout = -1, nparam = -1, ndata = -1;
  Metadata meta;
  std::string key, value;
  bool seen_cell = false, seen_in = false, seen_out = false;
  while (r.next(key, value)) {
    const std::string where = "line " + std::to_string(r.line());
    if (key == "kind") {
      if (value != "recurrent")
        r.fail_line("the file holds a '" + value +
                    "' model, not a recurrent sequence model (read it as that kind)");
    } else if (key == "cell") {
      spec.cell = parse_cell(value, std::string(source) + ": " + where), seen_cell = true;
    } else if (key == "input_size") {
      spec.input_size = r.size(value, key), seen_in = true;
    } else if (key == "output_size") {
      spec.output_size = r.size(value, key), seen_out = true;
    } else if (key == "hidden_sizes") {
      std::istringstream is(value);
      std::string tok;
      while (is >> tok) spec.hidden_sizes.push_back(r.size(tok, key));
    } else if (key == "loss") {
      spec.loss = parse_loss(value, std::string(source) + ": " + where);
    } else if (key == "output_mode") {
      spec.output_mode = parse_output_mode(value, std::string(source) + ": " + where);
    } else if (key == "input_normalizer") {
      nin = r.integer(value, key);
    } else if (key == "output_normalizer") {
      nout = r.integer(value, key);
    } else if (key == "meta") {
      const auto sp = value.find(' ');
      meta[value.substr(0, sp)] = sp == std::string::npos ? "" : unescape(value.substr(sp + 1));
    } else if (key == "parameters") {
      const auto sp = value.find(' ');
      if (sp == std::string::npos || value.substr(sp + 1) != "float32")
        r.fail_line("'parameters' needs a count and the type float32");
      nparam = r.integer(value.substr(0, sp), key);
    } else {
      r.fail_line("unknown key '" + key + "'");
    }
  }
  ndata = r.integer(value, "data");
  if (!seen_cell || !seen_in || !seen_out || spec.hidden_sizes.empty() || nparam < 0 || nin < 0 ||
      nout < 0)
    r.fail(
        "the header lacks one of cell, input_size, hidden_sizes, output_size, "
        "input_normalizer, output_normalizer, parameters");
  if (nin != 0 && nin != spec.input_size)
    r.fail("input_normalizer has " + std::to_string(nin) + " features, the model takes " +
           std::to_string(spec.input_size));
  if (nout != 0 && nout != spec.output_size)
    r.fail("output_normalizer has " + std::to_string(nout) + " features, the model gives " +
           std::to_string(spec.output_size));
  // The architecture's parameter count, computed before the model is built: a header whose sizes
  // need more values than the payload holds is rejected without allocating them.
  {
    const long long values = static_cast<long long>(r.remaining() / 4);
    long long count = 0;
    int in = spec.input_size;
    for (int h : spec.hidden_sizes) {
      count += RecurrentLayer<S>::parameter_count(spec.cell, in, h);
      if (count > values) break;
      in = h;
    }
    count += static_cast<long long>(spec.head_size()) * (in + 1);
    if (count > values || nparam > values || nin > values || nout > values)
      r.fail("the header's sizes need more values than the " + std::to_string(r.remaining()) +
             "-byte payload holds (truncated or corrupted header)");
  }
  SequenceModel<S> m(spec);
  if (nparam != m.parameter_count())
    r.fail("the header declares " + std::to_string(nparam) + " parameters, the architecture has " +
           std::to_string(m.parameter_count()));
  std::string_view p = r.payload(ndata);
  if (p.size() != std::size_t(4 * (nparam + 2 * nin + 2 * nout)))
    r.fail("payload is " + std::to_string(p.size()) + " bytes, the header's sizes need " +
           std::to_string(4 * (nparam + 2 * nin + 2 * nout)));
  m.parameters() = take<S>(p, nparam, false);
  if (nin > 0) {
    m.input_normalizer.mean = take<S>(p, nin, false);
    m.input_normalizer.std = take<S>(p, nin, false);
  }
  if (nout > 0) {
    m.output_normalizer.mean = take<S>(p, nout, false);
    m.output_normalizer.std = take<S>(p, nout, false);
  }
  for (const auto* n : {&m.input_normalizer, &m.output_normalizer})
    for (Eigen::Index i = 0; i < n->std.size(); ++i)
      if (!(n->std[i] > 0)) r.fail("a normalizer standard deviation is not positive");
  if (!m.parameters().allFinite()) r.fail("a parameter is not finite");
  m.metadata = std::move(meta);
  return m;
}

namespace {
constexpr std::string_view kConvKind = "conv_net";
constexpr long long kMaxStreamValues = 1 << 24;  // 64 MiB of float ring buffers

std::string layer_token(const ConvLayerSpec& l) {
  return std::to_string(l.channels) + ":" + std::to_string(l.kernel) + ":" +
         std::to_string(l.dilation);
}
}  // namespace

std::string model_kind(std::string_view bytes, std::string_view source) {
  Reader r(bytes, source, "dkf-model");
  std::string key, value;
  while (r.next(key, value))
    if (key == "kind") return value;
  return "recurrent";  // files written before conv nets carry no kind line
}

template <class S>
std::string serialize(const ConvNet<S>& m) {
  const auto& s = m.spec();
  std::ostringstream h;
  char dropout[64];
  std::snprintf(dropout, sizeof dropout, "%.17g", s.dropout);
  h << "dkf-model " << kModelFormatVersion << "\n";
  h << "kind " << kConvKind << "\n";
  h << "input_channels " << s.input_channels << "\n";
  h << "layers";
  for (const auto& l : s.layers) h << ' ' << layer_token(l);
  h << "\nhead_size " << s.head_size << "\n";
  h << "dropout " << dropout << "\n";
  h << "input_normalizer " << m.input_normalizer.size() << "\n";
  for (const auto& [k, v] : m.metadata) {
    if (k.empty() || k.find_first_of(" \t\n\r") != std::string::npos)
      throw std::invalid_argument("model metadata key '" + k + "' is empty or has white space");
    h << "meta " << k << ' ' << escape(v) << "\n";
  }
  h << "parameters " << m.parameter_count() << " float32\n";
  std::string payload;
  put(payload, m.parameters(), false);
  put(payload, m.input_normalizer.mean, false);
  put(payload, m.input_normalizer.std, false);
  h << "data " << payload.size() << "\n";
  return seal(h.str() + payload);
}

template <class S>
ConvNet<S> deserialize_conv_net(std::string_view bytes, std::string_view source) {
  Reader r(bytes, source, "dkf-model");
  ConvNetSpec spec;
  spec.layers.clear();
  long long nin = -1, nparam = -1;
  Metadata meta;
  std::string key, value;
  bool seen_kind = false, seen_in = false, seen_head = false, seen_layers = false;
  while (r.next(key, value)) {
    if (key == "kind") {
      if (value != kConvKind) r.fail_line("the file holds a '" + value + "' model, not a conv_net");
      seen_kind = true;
    } else if (!seen_kind) {
      // A recurrent file has no kind line (or "kind recurrent"); its first key is "cell".
      r.fail_line("the file holds a recurrent model (it has no 'kind conv_net' line before '" +
                  key + "'), not a conv_net");
    } else if (key == "input_channels") {
      spec.input_channels = r.size(value, key), seen_in = true;
    } else if (key == "layers") {
      std::istringstream is(value);
      std::string tok;
      while (is >> tok) {
        const auto a = tok.find(':'), b = tok.rfind(':');
        if (a == std::string::npos || a == b)
          r.fail_line("'layers' needs channels:kernel:dilation per layer, got '" + tok + "'");
        spec.layers.push_back({r.size(tok.substr(0, a), "layers channels"),
                               r.size(tok.substr(a + 1, b - a - 1), "layers kernel"),
                               r.size(tok.substr(b + 1), "layers dilation")});
      }
      seen_layers = true;
    } else if (key == "head_size") {
      spec.head_size = r.size(value, key), seen_head = true;
    } else if (key == "dropout") {
      char* end = nullptr;
      spec.dropout = std::strtod(value.c_str(), &end);
      if (value.empty() || end != value.c_str() + value.size())
        r.fail_line("'dropout' needs a number, got '" + value + "'");
    } else if (key == "input_normalizer") {
      nin = r.integer(value, key);
    } else if (key == "meta") {
      const auto sp = value.find(' ');
      meta[value.substr(0, sp)] = sp == std::string::npos ? "" : unescape(value.substr(sp + 1));
    } else if (key == "parameters") {
      const auto sp = value.find(' ');
      if (sp == std::string::npos || value.substr(sp + 1) != "float32")
        r.fail_line("'parameters' needs a count and the type float32");
      nparam = r.integer(value.substr(0, sp), key);
    } else {
      r.fail_line("unknown key '" + key + "'");
    }
  }
  if (!seen_kind)
    r.fail("the file holds a recurrent model (it has no 'kind conv_net' line), not a conv_net");
  const long long ndata = r.integer(value, "data");
  if (!seen_in || !seen_layers || !seen_head || nin < 0 || nparam < 0)
    r.fail(
        "the header lacks one of input_channels, layers, head_size, input_normalizer, "
        "parameters");
  try {
    spec.validate();
  } catch (const InputError& e) {
    r.fail(e.what());
  }
  // The streaming ring buffers are allocated with the net and hold no parameters, so a header of
  // few parameters but a huge dilation would ask for them unchecked by the payload size.
  {
    long long ring = 0;
    int in = spec.input_channels;
    for (const auto& l : spec.layers) {
      ring += (long long)in * ((long long)(l.kernel - 1) * l.dilation + 1);
      in = l.channels;
    }
    if (ring > kMaxStreamValues)
      r.fail("the layers' receptive fields need " + std::to_string(ring) +
             " buffered values for streaming, more than " + std::to_string(kMaxStreamValues) +
             " (corrupted header?)");
  }
  if (nin != 0 && nin != spec.input_channels)
    r.fail("input_normalizer has " + std::to_string(nin) + " features, the net takes " +
           std::to_string(spec.input_channels));
  // The architecture's parameter count before anything is allocated: a header whose sizes need
  // more values than the payload holds is refused.
  const long long values = static_cast<long long>(r.remaining() / 4);
  long long count = 0;
  int in = spec.input_channels;
  for (const auto& l : spec.layers) {
    count += (long long)l.channels * in * l.kernel + l.channels;
    if (count > values) break;
    in = l.channels;
  }
  count += (long long)spec.head_size * (in + 1);
  if (count > values || nparam > values || nin > values)
    r.fail("the header's sizes need more values than the " + std::to_string(r.remaining()) +
           "-byte payload holds (truncated or corrupted header)");
  if (nparam != count)
    r.fail("the header declares " + std::to_string(nparam) + " parameters, the architecture has " +
           std::to_string(count));
  std::string_view p = r.payload(ndata);
  if (p.size() != std::size_t(4 * (nparam + 2 * nin)))
    r.fail("payload is " + std::to_string(p.size()) + " bytes, the header's sizes need " +
           std::to_string(4 * (nparam + 2 * nin)));
  ConvNet<S> m(spec);
  m.parameters() = take<S>(p, nparam, false);
  if (nin > 0) {
    m.input_normalizer.mean = take<S>(p, nin, false);
    m.input_normalizer.std = take<S>(p, nin, false);
    for (Eigen::Index i = 0; i < nin; ++i)
      if (!(m.input_normalizer.std[i] > 0))
        r.fail("a normalizer standard deviation is not positive");
  }
  if (!m.parameters().allFinite()) r.fail("a parameter is not finite");
  m.metadata = std::move(meta);
  return m;
}

template <class S>
std::string serialize_trainer_state(const TrainerState<S>& s) {
  const bool f64 = sizeof(S) == 8;
  std::ostringstream h;
  char best[64];
  std::snprintf(best, sizeof best, "%a", s.best_val_loss);
  h << "dkf-trainer-state " << kModelFormatVersion << "\n";
  h << "scalar " << (f64 ? "float64" : "float32") << "\n";
  h << "next_epoch " << s.next_epoch << "\n";
  h << "optimizer_steps " << s.optimizer_steps << "\n";
  h << "best_val_loss " << best << "\n";
  h << "best_epoch " << s.best_epoch << "\n";
  h << "epochs_since_best " << s.epochs_since_best << "\n";
  h << "sizes " << s.optimizer_m.size() << ' ' << s.optimizer_v.size() << ' '
    << s.best_parameters.size() << "\n";
  std::string payload;
  put(payload, s.optimizer_m, f64);
  put(payload, s.optimizer_v, f64);
  put(payload, s.best_parameters, f64);
  h << "data " << payload.size() << "\n";
  return seal(h.str() + payload);
}

template <class S>
TrainerState<S> deserialize_trainer_state(std::string_view bytes, std::string_view source) {
  Reader r(bytes, source, "dkf-trainer-state");
  TrainerState<S> s;
  std::string key, value;
  long long nm = -1, nv = -1, nb = -1;
  const bool f64 = sizeof(S) == 8;
  while (r.next(key, value)) {
    if (key == "scalar") {
      if (value != (f64 ? "float64" : "float32"))
        r.fail_line("state stored as " + value + ", this trainer computes in " +
                    (f64 ? "float64" : "float32"));
    } else if (key == "next_epoch") {
      s.next_epoch = int(r.integer(value, key));
    } else if (key == "optimizer_steps") {
      s.optimizer_steps = r.integer(value, key);
    } else if (key == "best_val_loss") {
      s.best_val_loss = std::strtod(value.c_str(), nullptr);
    } else if (key == "best_epoch") {
      s.best_epoch = int(r.integer(value, key, -1));
    } else if (key == "epochs_since_best") {
      s.epochs_since_best = int(r.integer(value, key));
    } else if (key == "sizes") {
      std::istringstream is(value);
      std::string a, b, c;
      is >> a >> b >> c;
      nm = r.integer(a, key), nv = r.integer(b, key), nb = r.integer(c, key);
    } else {
      r.fail_line("unknown key '" + key + "'");
    }
  }
  if (nm < 0) r.fail("the header lacks 'sizes'");
  std::string_view p = r.payload(r.integer(value, "data"));
  // Each size is at most the payload's byte count, so the sum below cannot overflow.
  if (std::size_t(nm) > p.size() || std::size_t(nv) > p.size() || std::size_t(nb) > p.size())
    r.fail("payload size does not match the declared sizes");
  if (p.size() != std::size_t((nm + nv + nb) * (f64 ? 8 : 4)))
    r.fail("payload size does not match the declared sizes");
  s.optimizer_m = take<S>(p, nm, f64);
  s.optimizer_v = take<S>(p, nv, f64);
  s.best_parameters = take<S>(p, nb, f64);
  return s;
}

template std::string serialize<float>(const SequenceModel<float>&);
template std::string serialize<double>(const SequenceModel<double>&);
template SequenceModel<float> deserialize<float>(std::string_view, std::string_view);
template SequenceModel<double> deserialize<double>(std::string_view, std::string_view);
template std::string serialize<float>(const ConvNet<float>&);
template std::string serialize<double>(const ConvNet<double>&);
template ConvNet<float> deserialize_conv_net<float>(std::string_view, std::string_view);
template ConvNet<double> deserialize_conv_net<double>(std::string_view, std::string_view);
template std::string serialize_trainer_state<float>(const TrainerState<float>&);
template std::string serialize_trainer_state<double>(const TrainerState<double>&);
template TrainerState<float> deserialize_trainer_state<float>(std::string_view, std::string_view);
template TrainerState<double> deserialize_trainer_state<double>(std::string_view, std::string_view);

}  // namespace dkf::learn
