#include "io/results/results_writer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <map>
#include <nlohmann/json.hpp>

#include "common/units.hpp"
#include "io/common/atomic_file.hpp"
#include "io/common/number_format.hpp"
#include "io/common/staged_folder.hpp"
#include "io/formats/kfgins.hpp"
#include "io/results/results_rows.hpp"
#include "io/results/track_writer.hpp"

namespace dkf::io {

using units::kRadToDeg;

namespace {

std::string study_csv(const pipeline::JobResult& r) {
  std::string s = "start_s,length_s,horiz_end_m,err3d_end_m,rmse_horiz_m\n";
  for (const auto& o : r.study)
    s += fmt::format("{:.3f},{:.1f},{:.4f},{:.4f},{:.4f}\n", o.window.start_s, o.window.length_s,
                     o.horiz_end_m, o.err3d_end_m, o.rmse_horiz_m);
  return s;
}

constexpr const char* kCurvesCsvHeader = "start_s,length_s,t_since_start_s,err_horiz_m\n";

// Row by row into the file (the study's curves are 16 bytes an epoch in memory, their text twice
// that).
void append_curve_rows(AtomicFileWriter& out, const eval::OutageResult& o) {
  std::string& s = out.buffer();
  for (std::size_t i = 0; i < o.horiz_m.size(); ++i) {
    RowWriter w(s);
    w.fixed(o.window.start_s, 3).ch(',').fixed(o.window.length_s, 1).ch(',');
    w.fixed(o.t_since_start_s[i], 3).ch(',').fixed(o.horiz_m[i], 4).ch('\n');
    w.done();
    out.maybe_flush();
  }
}

void write_curves_csv(AtomicFileWriter& out, const pipeline::JobResult& r) {
  out.buffer() += kCurvesCsvHeader;
  for (const auto& o : r.study) append_curve_rows(out, o);
}

nlohmann::json summary_json(const pipeline::JobResult& r, const RunDescription& d,
                            const std::vector<std::string>& files) {
  nlohmann::json j;
  j["filter"] = d.filter_name;
  j["dataset"] = d.dataset;
  j["data_notes"] = d.notes;
  j["config_file"] = d.config_file;
  j["command_line"] = d.command_line;
  j["files"] = files;
  j["epochs"] = r.stats.epochs;
  j["run_seconds"] = r.run_seconds;
  const auto nis = [](const filter::InnovationStats& n) {
    return nlohmann::json{{"count", n.count},
                          {"mean", n.mean()},
                          {"mean_over_expected", n.mean_ratio()},
                          {"share_outside_95_band", n.share_outside_95()},
                          {"max", n.max_nis}};
  };
  j["gnss"] = {{"due", r.stats.gnss_due},
               {"used", r.stats.gnss_used},
               {"rejected_by_gate", r.stats.gnss_rejected},
               {"reacquired", r.stats.gnss_reacquired},
               {"downweighted_by_gate", r.stats.gnss_downweighted},
               {"velocity_used", r.stats.gnss_vel_used},
               {"velocity_rejected_by_gate", r.stats.gnss_vel_rejected},
               {"hidden_by_outages", r.stats.gnss_hidden},
               {"stale_in_data_gaps", r.stats.gnss_stale},
               {"nis_position", nis(r.stats.nis_pos)},
               {"nis_position_after_resume", nis(r.stats.nis_pos_resumed)},
               {"nis_velocity", nis(r.stats.nis_vel)}};
  // Per quality flag, where the data has one (RTKLIB's Q): a float solution may be rejected where a
  // fix must not be.
  nlohmann::json byq = nlohmann::json::object();
  for (int q = 1; q < 8; ++q)
    if (r.stats.gnss_tried_by_quality[q])
      byq[std::to_string(q)] = {{"tried", r.stats.gnss_tried_by_quality[q]},
                                {"rejected_by_gate", r.stats.gnss_rejected_by_quality[q]}};
  if (!byq.empty()) j["gnss"]["by_quality"] = byq;
  const auto& t = r.time_report;
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : t.events) {
    const char* k = e.kind == filter::TimeEvent::Kind::kGap         ? "gap"
                    : e.kind == filter::TimeEvent::Kind::kBackward  ? "backward"
                    : e.kind == filter::TimeEvent::Kind::kSynthetic ? "synthetic"
                                                                    : "duplicate";
    ev.push_back({{"kind", k}, {"record", e.index}, {"t_s", e.t_s}, {"dt_s", e.dt_s}});
  }
  j["imu_time"] = {{"records", t.input_records},
                   {"kept", t.kept_records},
                   {"backward_dropped", t.backward},
                   {"duplicate_dropped", t.duplicate},
                   {"synthetic_dropped", t.synthetic},
                   {"gaps", t.gaps},
                   {"longest_gap_s", t.longest_gap_s},
                   {"median_dt_s", t.median_dt_s},
                   {"events", ev}};
  nlohmann::json gaps = nlohmann::json::array();
  for (const auto& g : r.stats.gaps) gaps.push_back({{"t_s", g.t_s}, {"length_s", g.length_s}});
  j["gaps_bridged"] = gaps;
  j["rmse_with_gnss_m"] = {{"horizontal", r.rmse_horiz_with_gnss_m}, {"3d", r.rmse_3d_with_gnss_m}};
  nlohmann::json co = nlohmann::json::array();
  for (const auto& o : r.configured_outages)
    co.push_back({{"start_s", o.window.start_s},
                  {"length_s", o.window.length_s},
                  {"horiz_end_m", o.horiz_end_m},
                  {"err3d_end_m", o.err3d_end_m},
                  {"rmse_horiz_m", o.rmse_horiz_m}});
  j["outages"] = co;
  nlohmann::json st = nlohmann::json::array();
  for (const auto& s : r.study_summary)
    st.push_back({{"length_s", s.length_s},
                  {"count", s.count},
                  {"median_horiz_end_m", s.median_m},
                  {"mean_horiz_end_m", s.mean_m},
                  {"p95_horiz_end_m", s.p95_m},
                  {"max_horiz_end_m", s.max_m}});
  j["outage_study"] = st;
  j["motion"] = {{"source", d.motion_source},
                 {"updates", r.stats.motion_updates},
                 {"silent_epochs", r.stats.motion_silent},
                 {"zero_velocity_updates", r.stats.zero_velocity_updates},
                 {"speeds_rejected_by_gate", r.stats.motion_speed_rejected}};
  if (r.odometry) {
    const eval::OdometryResult& o = r.odometry->result;
    nlohmann::json pl = nlohmann::json::array();
    for (const auto& l : o.per_length)
      pl.push_back({{"length_m", l.length_m},
                    {"segments", l.segments},
                    {"t_rel_pct", l.t_rel_pct},
                    {"r_rel_deg_per_100m", l.r_rel_deg_per_100m}});
    j["odometry"] = {{"t_rel_pct", o.t_rel_pct}, {"r_rel_deg_per_100m", o.r_rel_deg_per_100m},
                     {"segments", o.segments},   {"path_length_m", o.path_length_m},
                     {"frames", o.frames},       {"per_length", pl}};
  }
  return j;
}

}  // namespace

std::string summary_text(const pipeline::JobResult& r, const RunDescription& d,
                         const std::vector<std::string>& files) {
  std::string s;
  s += fmt::format("# {} on {}\n\n", d.filter_name, d.dataset);
  if (!d.config_file.empty()) s += fmt::format("Configuration: `{}`\n\n", d.config_file);
  if (!files.empty()) s += fmt::format("Files: {}\n\n", fmt::join(files, ", "));
  const auto& t = r.time_report;
  s += fmt::format(
      "- IMU records: {} read, {} used ({} backward and {} duplicate time tags, {} interpolated "
      "(synthetic) records dropped); {} gaps longer than the limit (longest {:.3f} s), bridged; "
      "median "
      "interval {:.4f} s\n",
      t.input_records, t.kept_records, t.backward, t.duplicate, t.synthetic, t.gaps,
      t.longest_gap_s, t.median_dt_s);
  s += fmt::format(
      "- GNSS fixes: {} due, {} used, {} rejected by the innovation gate, {} hidden by outages, {} "
      "without an IMU epoch within the tolerance (before the filter starts, or in data gaps)\n",
      r.stats.gnss_due, r.stats.gnss_used, r.stats.gnss_rejected, r.stats.gnss_hidden,
      r.stats.gnss_stale);
  const filter::InnovationStats& np = r.stats.nis_pos;
  if (np.count)
    s += fmt::format(
        "- GNSS position NIS: mean {:.2f} ({:.2f} x the expected 3), {:.1f} % outside the 95 % "
        "band (expected 5 %); within 10 s after GNSS resumed: mean {:.2f} over {} fixes; {} fixes "
        "re-acquired after a run of rejections; {} beyond the gate applied down-weighted\n",
        np.mean(), np.mean_ratio(), 100.0 * np.share_outside_95(), r.stats.nis_pos_resumed.mean(),
        r.stats.nis_pos_resumed.count, r.stats.gnss_reacquired, r.stats.gnss_downweighted);
  s += fmt::format(
      "- Position RMSE against the reference with GNSS: {:.3f} m horizontal, {:.3f} m 3D\n",
      r.rmse_horiz_with_gnss_m, r.rmse_3d_with_gnss_m);
  s += fmt::format("- Filter run time: {:.3f} s for {} epochs\n", r.run_seconds, r.stats.epochs);
  if (!r.configured_outages.empty()) {
    s += "\n| outage start (s) | length (s) | horizontal error at end (m) | 3D error at end (m) | "
         "horizontal RMSE (m) |\n";
    s += "|---|---|---|---|---|\n";
    for (const auto& o : r.configured_outages)
      s += fmt::format("| {:.1f} | {:.1f} | {:.2f} | {:.2f} | {:.2f} |\n", o.window.start_s,
                       o.window.length_s, o.horiz_end_m, o.err3d_end_m, o.rmse_horiz_m);
  }
  if (!r.study_summary.empty()) {
    s += "\nOutage study: horizontal error at the end of each simulated outage (m)\n\n";
    s += "| outage | count | median | mean | 95th percentile | max |\n|---|---|---|---|---|---|\n";
    for (const auto& o : r.study_summary)
      s += fmt::format("| {:.0f} s | {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} |\n", o.length_s,
                       o.count, o.median_m, o.mean_m, o.p95_m, o.max_m);
  }
  return s;
}

namespace {

constexpr const char* kMotionCsvHeader =
    "time_s,stationary,p_stationary,sigma_lat_mps,sigma_up_mps,speed_mps,sigma_speed_mps,"
    "ins_speed_mps,ref_speed_mps\n";

constexpr const char* kInnovationsCsvHeader =
    "time_s,kind,innov_n,innov_e,innov_d,sigma_n,sigma_e,sigma_d,nis,gate_chi2,result,quality\n";

/// The GNSS updates tried at an epoch: position (m) and velocity (m/s) innovations, INS minus fix,
/// their standard deviations from the filter's S, the NIS, the gate and what became of the fix
/// (used, rejected, reacquired: applied after a run of rejections, its innovation before; or
/// downweighted: beyond the gate, applied with R scaled).
void append_innovation_rows(std::string& out, const filter::EpochRecord& e) {
  const auto row = [&](const char* kind, const Eigen::Vector3d& y, const Eigen::Vector3d& s,
                       double nis, const char* result) {
    RowWriter w(out);
    w.fixed(e.t_s, 3).ch(',').text(kind).ch(',');
    for (int i = 0; i < 3; ++i) w.fixed(y(i), 4).ch(',');
    for (int i = 0; i < 3; ++i) w.fixed(s(i), 4).ch(',');
    w.fixed(nis, 3).ch(',').fixed(e.gnss_gate_chi2, 3).ch(',').text(result).ch(',');
    w.integer(e.gnss_quality).ch('\n');
  };
  if (e.gnss_used || e.gnss_rejected)
    row("position", e.gnss_innovation_m, e.gnss_innovation_sigma_m, e.nis,
        e.gnss_reacquired     ? "reacquired"
        : e.gnss_downweighted ? "downweighted"
        : e.gnss_used         ? "used"
                              : "rejected");
  if (e.gnss_vel_tried)
    row("velocity", e.gnss_vel_innovation_mps, e.gnss_vel_innovation_sigma_mps, e.gnss_vel_nis,
        e.gnss_vel_rejected ? "rejected" : "used");
}

/// One motion pseudo-measurement: what was applied, the INS's forward speed before it, and the
/// reference's (the INS's minus the velocity error, along the body x axis).
void append_motion_row(std::string& out, const filter::EpochRecord& rec,
                       const pipeline::EpochError& err) {
  const filter::MotionDiag& m = rec.motion;
  const Eigen::Matrix3d C_nb = rec.nav.C_bn().transpose();
  const double ins_speed = (C_nb * rec.nav.v_n).x();
  const double ref_speed = err.valid && err.vel_ned_mps.allFinite()
                               ? (C_nb * (rec.nav.v_n - err.vel_ned_mps)).x()
                               : std::numeric_limits<double>::quiet_NaN();
  RowWriter w(out);
  w.fixed(rec.t_s, 3).ch(',').integer(m.stationary ? 1 : 0).ch(',');
  w.general(m.p_stationary, 4).ch(',').general(m.sigma_lat_mps, 4).ch(',');
  w.general(m.sigma_up_mps, 4).ch(',').fixed(m.forward_speed_mps, 4).ch(',');
  w.general(m.sigma_forward_mps, 4).ch(',').fixed(ins_speed, 4).ch(',').fixed(ref_speed, 4);
  w.ch('\n');
}

// The files a results folder holds that the writer owns: never carried over from an earlier run.
std::vector<std::string> owned_names() {
  return {"solution.csv",        "biases.csv",       "errors.csv",        "solution.geojson",
          "solution.kml",        "outage_study.csv", "outage_curves.csv", "summary.json",
          "summary.md",          "NavResult.nav",    "ImuErr.txt",        "motion.csv",
          "gnss_innovations.csv"};
}
}  // namespace

struct ResultsWriter::Files {
  Files(const std::filesystem::path& target, const RunDescription& d, const TrackLayout& layout)
      : staged(target, owned_names()),
        dir(staged.path()),
        desc(d),
        outages(layout.outages),
        solution(dir / "solution.csv"),
        biases(dir / "biases.csv"),
        errors(dir / "errors.csv"),
        innovations(dir / "gnss_innovations.csv"),
        geojson(dir / "solution.geojson", d.filter_name, layout.point_step),
        kml(dir / "solution.kml", d.filter_name, d.dataset, layout.point_step) {
    if (d.kfgins) {
      nav.emplace(dir / "NavResult.nav");
      imu_err.emplace(dir / "ImuErr.txt");
    }
    if (d.motion_csv) {
      motion.emplace(dir / "motion.csv");
      motion->buffer() += kMotionCsvHeader;
    }
    solution.buffer() += d.gps_origin_s ? kSolutionCsvHeaderGpsTime : kSolutionCsvHeader;
    biases.buffer() += kBiasesCsvHeader;
    errors.buffer() += kErrorsCsvHeader;
    innovations.buffer() += kInnovationsCsvHeader;
  }
  StagedFolder staged;  // first member: created before, removed after the files in it
  bool in_outage(double t_s) const {
    for (const auto& o : outages)
      if (t_s >= o.start_s && t_s < o.end_s()) return true;
    return false;
  }
  std::filesystem::path dir;
  RunDescription desc;
  std::vector<filter::Outage> outages;
  std::optional<AtomicFileWriter> nav, imu_err, motion;
  AtomicFileWriter solution, biases, errors, innovations;
  GeoJsonTrackWriter geojson;
  KmlTrackWriter kml;
  // The study's curves as its outages close (outage_closed): written in the windows' order, the
  // outages that close before an earlier window kept (by window index; empty: no result) until it
  // has closed. Touched only by the study's thread until finish().
  std::optional<AtomicFileWriter> curves;
  std::size_t curves_next = 0;
  std::map<std::size_t, std::optional<eval::OutageResult>> curves_waiting;
  void write_curve(const eval::OutageResult* r) {
    if (!r) return;
    if (!curves) {
      curves.emplace(dir / "outage_curves.csv");
      curves->buffer() += kCurvesCsvHeader;
    }
    append_curve_rows(*curves, *r);
  }
};

ResultsWriter::ResultsWriter(const std::filesystem::path& dir, const RunDescription& desc,
                             const TrackLayout& layout)
    : files_(std::make_unique<Files>(dir, desc, layout)) {}

ResultsWriter::~ResultsWriter() = default;

void ResultsWriter::append(const filter::EpochRecord& e, const pipeline::EpochError& err) {
  Files& f = *files_;
  if (f.nav) {
    NavState x = e.nav;
    x.t_s = e.t_s;
    append_kfgins_nav_row(f.nav->buffer(), x, f.desc.gps_origin_s);
    f.nav->maybe_flush();
    append_kfgins_imu_err_row(f.imu_err->buffer(), e, f.desc.gps_origin_s);
    f.imu_err->maybe_flush();
  }
  append_solution_row(f.solution.buffer(), e, f.desc.gps_origin_s);
  f.solution.maybe_flush();
  append_biases_row(f.biases.buffer(), e);
  f.biases.maybe_flush();
  append_errors_row(f.errors.buffer(), e, err);
  f.errors.maybe_flush();
  if (e.gnss_used || e.gnss_rejected || e.gnss_vel_tried) {
    append_innovation_rows(f.innovations.buffer(), e);
    f.innovations.maybe_flush();
  }
  if (f.motion && e.motion.applied) {
    append_motion_row(f.motion->buffer(), e, err);
    f.motion->maybe_flush();
  }
  const bool outage = f.in_outage(e.t_s);
  f.geojson.add(e, outage);
  f.kml.add(e, outage);
}

void ResultsWriter::outage_closed(std::size_t window, const eval::OutageResult* result) {
  Files& f = *files_;
  if (window != f.curves_next) {
    f.curves_waiting.emplace(window, result ? std::optional(*result) : std::nullopt);
    return;
  }
  f.write_curve(result);
  ++f.curves_next;
  for (auto it = f.curves_waiting.begin();
       it != f.curves_waiting.end() && it->first == f.curves_next;
       it = f.curves_waiting.erase(it)) {
    f.write_curve(it->second ? &*it->second : nullptr);
    ++f.curves_next;
  }
}

std::vector<std::string> ResultsWriter::finish(const pipeline::JobResult& r) {
  Files& f = *files_;
  // Defensive: every window started closes, and they start in order, so nothing should wait here.
  for (auto& [window, result] : f.curves_waiting) f.write_curve(result ? &*result : nullptr);
  f.curves_waiting.clear();
  std::vector<AtomicFileWriter*> all;
  all.reserve(16);
  if (f.nav) {
    all.push_back(&*f.nav);
    all.push_back(&*f.imu_err);
  }
  if (f.motion) all.push_back(&*f.motion);
  for (AtomicFileWriter* w : {&f.solution, &f.biases, &f.errors, &f.innovations}) all.push_back(w);
  all.push_back(&f.geojson.finish());
  all.push_back(&f.kml.finish());
  std::optional<AtomicFileWriter> study, curves;
  if (!r.study.empty()) {
    study.emplace(f.dir / "outage_study.csv");
    study->buffer() = study_csv(r);
    all.push_back(&*study);
    if (f.curves) {
      all.push_back(&*f.curves);
    } else {
      curves.emplace(f.dir / "outage_curves.csv");
      write_curves_csv(*curves, r);
      all.push_back(&*curves);
    }
  }
  AtomicFileWriter json(f.dir / "summary.json"), md(f.dir / "summary.md");
  all.push_back(&json);
  all.push_back(&md);
  std::vector<std::string> names;
  names.reserve(all.size());
  for (const AtomicFileWriter* w : all) names.push_back(w->path().filename().string());
  json.buffer() = summary_json(r, f.desc, names).dump(2) + "\n";
  md.buffer() = summary_text(r, f.desc, names);
  // Every file synced at once, then renamed (each still synced before its rename).
  sync_all(all);
  for (AtomicFileWriter* w : all) w->commit();
  f.staged.commit();
  return names;
}

std::vector<std::string> write_results(const std::filesystem::path& dir,
                                       const pipeline::JobResult& r, const RunDescription& d) {
  TrackLayout layout;
  // Every epoch at 10 Hz, every 10th at higher rates: a viewer needs no more.
  layout.point_step = r.stats.epochs > 20000 ? 10 : 1;
  layout.outages = d.outage_windows;
  if (layout.outages.empty())
    for (const auto& o : r.configured_outages) layout.outages.push_back(o.window);
  ResultsWriter w(dir, d, layout);
  for (std::size_t i = 0; i < r.records.size(); ++i) w.append(r.records[i], r.errors[i]);
  return w.finish(r);
}

}  // namespace dkf::io
