#pragma once
// Numbers into text without a format string per field: the per-epoch rows of the results files
// (48 numbers an epoch, 2.3 million on a 100 Hz KITTI drive) spent most of their time in fmt's
// format-string machinery. Each call writes exactly the bytes fmt::format gives for the spec it
// names ("{:.Nf}", "{:.Ng}", "{}" of an integer): the digits come from one multiplication by a
// power of ten and an integer, and wherever that could round differently from the exact decimal
// value (within the multiplication's error of a tie, beyond 2^52, zero in "g", NaN, infinities,
// subnormals) the value goes through fmt itself. tests/io/test_number_format.cpp compares the two
// on millions of values.
#include <cstddef>
#include <string>
#include <string_view>

namespace dkf::io {

/// Appends text to a std::string through a raw pointer (cheaper than a back_insert_iterator per
/// character); the string is trimmed to what was written by done() or on destruction. Nothing
/// else may touch the string meanwhile.
class RowWriter {
 public:
  explicit RowWriter(std::string& s, std::size_t expected_bytes = 256);
  RowWriter(const RowWriter&) = delete;
  RowWriter& operator=(const RowWriter&) = delete;
  ~RowWriter() { done(); }
  void done();

  /// "{:.Nf}", precision 0-17.
  RowWriter& fixed(double v, int precision);
  /// "{:.Ng}", precision 1-17.
  RowWriter& general(double v, int precision);
  /// "{}" of an integer.
  RowWriter& integer(long long v);
  RowWriter& ch(char c) {
    ensure(1);
    *p_++ = c;
    return *this;
  }
  RowWriter& text(std::string_view t);

 private:
  void ensure(std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n) grow(n);
  }
  void grow(std::size_t n);
  std::string* s_;
  char* p_ = nullptr;
  char* end_ = nullptr;
};

}  // namespace dkf::io
