#include "io/formats/stream_sources.hpp"

#include <fmt/format.h>

#include "common/error.hpp"

namespace dkf::io {

namespace fs = std::filesystem;

KittiCsvRecordSource::KittiCsvRecordSource(const fs::path& file, const KittiOptions& opt,
                                           bool times_only)
    : src_(file), opt_(opt), split_(opt.gnss_rate_hz) {
  info_.name = kitti_csv_name(file);
  // The first record is read whole (its time of day is the data set's clock origin).
  if (!read_line()) throw InputError(fmt::format("{}: header row but no data rows", file.string()));
  if (times_only) src_.times_only();
}

bool KittiCsvRecordSource::read_line() {
  if (done_) return false;
  KittiCsvRecord rec;
  if (!src_.next(rec)) {
    done_ = true;
    return false;
  }
  if (!started_) info_.t0_source_s = rec.time_of_day_s;
  started_ = true;
  imu_.push_back(rec.imu);
  const KittiCsvSplit::Parts p = split_.next(rec.imu.t_s);
  if (p.reference) ref_.push_back(rec.reference);
  if (p.gnss) gnss_.push_back(kitti_fix_from_reference(rec.reference, opt_));
  return true;
}

bool KittiCsvRecordSource::next_imu(ImuSample& out) {
  while (imu_.empty())
    if (!read_line()) return false;
  out = imu_.front();
  imu_.pop_front();
  return true;
}

bool KittiCsvRecordSource::next_gnss(GnssFix& out) {
  while (gnss_.empty())
    if (!read_line()) return false;
  out = gnss_.front();
  gnss_.pop_front();
  return true;
}

bool KittiCsvRecordSource::next_reference(NavState& out) {
  while (ref_.empty())
    if (!read_line()) return false;
  out = ref_.front();
  ref_.pop_front();
  return true;
}

DkfCsvRecordSource::DkfCsvRecordSource(const fs::path& dir)
    : imu_(dir / "imu.csv"), gnss_(dir / "gnss.csv") {
  info_.name = dir.filename().string();
  if (fs::exists(dir / "truth.csv")) truth_ = std::make_unique<TruthCsvSource>(dir / "truth.csv");
}

SourceOpener stream_opener(const DataConfig& cfg) {
  if (cfg.path.empty()) return {};
  const DataFormat& f = data_format(cfg.format, "data.format");
  return f.open_stream ? f.open_stream(cfg) : SourceOpener{};
}

SourceOpener kitti_csv_opener(const DataConfig& cfg) {
  const fs::path path = cfg.path;
  const KittiOptions opt = cfg.kitti;
  return [path, opt](bool times_only) -> std::unique_ptr<RecordSource> {
    return std::make_unique<KittiCsvRecordSource>(path, opt, times_only);
  };
}

SourceOpener dkf_csv_opener(const DataConfig& cfg) {
  const fs::path dir = cfg.path;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: no such folder (expected imu.csv, gnss.csv)", dir.string()));
  return [dir](bool) -> std::unique_ptr<RecordSource> {
    return std::make_unique<DkfCsvRecordSource>(dir);
  };
}

}  // namespace dkf::io
