#include "io/formats/sim_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "io/common/atomic_file.hpp"

namespace dkf::io {

void write_hidden_csv(const std::vector<sim::ImuErrorTrace>& trace,
                      const std::filesystem::path& file) {
  std::string out =
      "# dkf hidden.csv: simulated IMU error truth (bias includes every bias term, not white "
      "noise)\n"
      "t_s,temperature_C,bgx_radps,bgy_radps,bgz_radps,bax_mps2,bay_mps2,baz_mps2\n";
  out.reserve(out.size() + trace.size() * 120);
  for (const auto& r : trace) {
    // No thermal model: the column is empty rather than a made-up temperature.
    const std::string temp =
        std::isnan(r.temperature_C) ? "" : fmt::format("{:.6f}", r.temperature_C);
    out += fmt::format("{:.9f},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", r.t_s, temp,
                       r.b_gyro_b.x(), r.b_gyro_b.y(), r.b_gyro_b.z(), r.b_acc_b.x(), r.b_acc_b.y(),
                       r.b_acc_b.z());
  }
  write_file_atomic(file, out);
}

}  // namespace dkf::io
