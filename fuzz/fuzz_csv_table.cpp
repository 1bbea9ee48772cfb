// The generic CSV table under every CSV reader: header, comments, field splitting, number parsing.
#include "fuzz_common.hpp"
#include "io/common/csv_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dkf::fuzz::expect_input_error_only([&] {
    const auto t = dkf::io::parse_csv_table(dkf::fuzz::as_text(data, size), "fuzz.csv");
    // A table that parses must be rectangular: the readers index rows by header column.
    for (const auto& r : t.rows)
      if (r.size() != t.columns.size()) __builtin_trap();
  });
  return 0;
}
