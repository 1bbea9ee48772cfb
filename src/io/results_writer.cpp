#include "io/results_writer.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "common/units.hpp"
#include "io/atomic_file.hpp"
#include "io/kfgins.hpp"

namespace dkf::io {

using units::kRadToDeg;

namespace {

std::string solution_csv(const eval::JobResult& r) {
  std::string s =
      "time_s,lat_deg,lon_deg,h_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,yaw_deg,sigma_n_m,sigma_"
      "e_m,sigma_d_m,"
      "sigma_vn_mps,sigma_ve_mps,sigma_vd_mps,sigma_att_n_deg,sigma_att_e_deg,sigma_att_d_deg,gnss_"
      "used,in_outage,"
      "model_prior\n";
  s.reserve(r.records.size() * 260);
  for (const auto& e : r.records) {
    const Eigen::Vector3d rpy = e.nav.rpy() * kRadToDeg;
    const auto& q = e.sigma;
    s += fmt::format(
        "{:.6f},{:.10f},{:.10f},{:.4f},{:.4f},{:.4f},{:.4f},{:.5f},{:.5f},{:.5f},{:.4g},{:.4g},{:."
        "4g},"
        "{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:d},{:d},{:d}\n",
        e.t_s, e.nav.lat_rad * kRadToDeg, e.nav.lon_rad * kRadToDeg, e.nav.h_m, e.nav.v_n.x(),
        e.nav.v_n.y(), e.nav.v_n.z(), rpy.x(), rpy.y(), rpy.z(), q(0), q(1), q(2), q(3), q(4), q(5),
        q(6) * kRadToDeg, q(7) * kRadToDeg, q(8) * kRadToDeg, e.gnss_used ? 1 : 0,
        e.in_outage ? 1 : 0, e.model_prior ? 1 : 0);
  }
  return s;
}

std::string biases_csv(const eval::JobResult& r) {
  std::string s =
      "time_s,bax_mps2,bay_mps2,baz_mps2,bgx_degph,bgy_degph,bgz_degph,sigma_bax_mps2,sigma_bay_"
      "mps2,sigma_baz_mps2,"
      "sigma_bgx_degph,sigma_bgy_degph,sigma_bgz_degph\n";
  const double dph = kRadToDeg * 3600.0;
  for (const auto& e : r.records) {
    const auto& b = e.bias;
    const auto& q = e.sigma;
    s += fmt::format(
        "{:.6f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g}"
        "\n",
        e.t_s, b.b_acc_b.x(), b.b_acc_b.y(), b.b_acc_b.z(), b.b_gyro_b.x() * dph,
        b.b_gyro_b.y() * dph, b.b_gyro_b.z() * dph, q(9), q(10), q(11), q(12) * dph, q(13) * dph,
        q(14) * dph);
  }
  return s;
}

std::string errors_csv(const eval::JobResult& r) {
  std::string s =
      "time_s,err_n_m,err_e_m,err_d_m,err_horiz_m,err_3d_m,err_vn_mps,err_ve_mps,err_vd_mps,err_"
      "att_n_deg,err_att_e_deg,"
      "err_att_d_deg,in_outage\n";
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    const auto& e = r.errors[i];
    if (!e.valid) continue;
    const Eigen::Vector3d a = e.att_rad * kRadToDeg;
    s += fmt::format(
        "{:.6f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.5f},{:.5f},{:.5f},{:d}"
        "\n",
        r.records[i].t_s, e.pos_ned_m.x(), e.pos_ned_m.y(), e.pos_ned_m.z(),
        e.pos_ned_m.head<2>().norm(), e.pos_ned_m.norm(), e.vel_ned_mps.x(), e.vel_ned_mps.y(),
        e.vel_ned_mps.z(), a.x(), a.y(), a.z(), r.records[i].in_outage ? 1 : 0);
  }
  return s;
}

std::string study_csv(const eval::JobResult& r) {
  std::string s = "start_s,length_s,horiz_end_m,err3d_end_m,rmse_horiz_m\n";
  for (const auto& o : r.study)
    s += fmt::format("{:.3f},{:.1f},{:.4f},{:.4f},{:.4f}\n", o.window.start_s, o.window.length_s,
                     o.horiz_end_m, o.err3d_end_m, o.rmse_horiz_m);
  return s;
}

std::string curves_csv(const eval::JobResult& r) {
  std::string s = "start_s,length_s,t_since_start_s,err_horiz_m\n";
  for (const auto& o : r.study)
    for (std::size_t i = 0; i < o.horiz_m.size(); ++i)
      s += fmt::format("{:.3f},{:.1f},{:.3f},{:.4f}\n", o.window.start_s, o.window.length_s,
                       o.t_since_start_s[i], o.horiz_m[i]);
  return s;
}

// The track split into runs of epochs with the same outage flag, each run one feature (an outage's
// run starts at the last epoch before it, so the line is continuous).
std::vector<std::pair<bool, std::vector<const filter::EpochRecord*>>> track_runs(
    const eval::JobResult& r) {
  std::vector<std::pair<bool, std::vector<const filter::EpochRecord*>>> runs;
  for (const auto& e : r.records) {
    if (runs.empty() || runs.back().first != e.in_outage) {
      std::vector<const filter::EpochRecord*> v;
      if (!runs.empty()) v.push_back(runs.back().second.back());
      runs.emplace_back(e.in_outage, std::move(v));
    }
    runs.back().second.push_back(&e);
  }
  return runs;
}

std::string geojson(const eval::JobResult& r, const RunDescription& d) {
  nlohmann::json fc = {{"type", "FeatureCollection"}, {"features", nlohmann::json::array()}};
  for (const auto& [outage, pts] : track_runs(r)) {
    nlohmann::json coords = nlohmann::json::array();
    // Every epoch at 10 Hz, every 10th at higher rates: a viewer needs no more.
    const std::size_t step = r.stats.epochs > 20000 ? 10 : 1;
    for (std::size_t i = 0; i < pts.size(); i += step)
      coords.push_back(
          {pts[i]->nav.lon_rad * kRadToDeg, pts[i]->nav.lat_rad * kRadToDeg, pts[i]->nav.h_m});
    if (coords.size() < 2 && pts.size() >= 2)
      coords.push_back({pts.back()->nav.lon_rad * kRadToDeg, pts.back()->nav.lat_rad * kRadToDeg,
                        pts.back()->nav.h_m});
    fc["features"].push_back({{"type", "Feature"},
                              {"properties",
                               {{"kind", outage ? "gnss_outage" : "gnss"},
                                {"filter", d.filter_name},
                                {"start_s", pts.front()->t_s},
                                {"end_s", pts.back()->t_s}}},
                              {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}});
  }
  return fc.dump() + "\n";
}

std::string xml_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string kml(const eval::JobResult& r, const RunDescription& d) {
  std::string s =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml "
      "xmlns=\"http://www.opengis.net/kml/2.2\"><Document>\n";
  s += fmt::format("<name>{} on {}</name>\n", xml_escape(d.filter_name), xml_escape(d.dataset));
  s +=
      "<Style id=\"gnss\"><LineStyle><color>ff404040</color><width>2</width></LineStyle></Style>\n";
  s += "<Style "
       "id=\"outage\"><LineStyle><color>ff0000ff</color><width>4</width></LineStyle></Style>\n";
  for (const auto& [outage, pts] : track_runs(r)) {
    s += fmt::format(
        "<Placemark><name>{} {:.1f}-{:.1f} s</name><styleUrl>#{}</styleUrl><LineString>"
        "<altitudeMode>absolute</altitudeMode><coordinates>\n",
        outage ? "GNSS outage" : "GNSS", pts.front()->t_s, pts.back()->t_s,
        outage ? "outage" : "gnss");
    const std::size_t step = r.stats.epochs > 20000 ? 10 : 1;
    for (std::size_t i = 0; i < pts.size(); i += step)
      s += fmt::format("{:.9f},{:.9f},{:.3f}\n", pts[i]->nav.lon_rad * kRadToDeg,
                       pts[i]->nav.lat_rad * kRadToDeg, pts[i]->nav.h_m);
    s += "</coordinates></LineString></Placemark>\n";
  }
  return s + "</Document></kml>\n";
}

nlohmann::json summary_json(const eval::JobResult& r, const RunDescription& d) {
  nlohmann::json j;
  j["filter"] = d.filter_name;
  j["dataset"] = d.dataset;
  j["data_notes"] = d.notes;
  j["config_file"] = d.config_file;
  j["command_line"] = d.command_line;
  j["epochs"] = r.stats.epochs;
  j["run_seconds"] = r.run_seconds;
  j["gnss"] = {{"due", r.stats.gnss_due},
               {"used", r.stats.gnss_used},
               {"rejected_by_gate", r.stats.gnss_rejected},
               {"hidden_by_outages", r.stats.gnss_hidden},
               {"stale_in_data_gaps", r.stats.gnss_stale}};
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
  return j;
}

}  // namespace

std::string summary_text(const eval::JobResult& r, const RunDescription& d) {
  std::string s;
  s += fmt::format("# {} on {}\n\n", d.filter_name, d.dataset);
  if (!d.config_file.empty()) s += fmt::format("Configuration: `{}`\n\n", d.config_file);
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

// KF-GINS's ImuErr.txt layout: time (seconds of week), gyro bias (deg/h) x y z, accel bias (mGal)
// x y z. KF-GINS adds scale factors; dkf estimates none, so there are 7 columns.
std::string kfgins_imu_err(const eval::JobResult& r, std::optional<double> gps_origin_s) {
  std::string s;
  const double dph = kRadToDeg * 3600.0;
  for (const auto& e : r.records) {
    int week = 0;
    double sow = e.t_s;
    if (gps_origin_s) gps_week_sow(*gps_origin_s + e.t_s, week, sow);
    const auto& b = e.bias;
    s += fmt::format("{:.6f} {:.6f} {:.6f} {:.6f} {:.4f} {:.4f} {:.4f}\n", sow,
                     b.b_gyro_b.x() * dph, b.b_gyro_b.y() * dph, b.b_gyro_b.z() * dph,
                     b.b_acc_b.x() / units::kMilliGalToMps2, b.b_acc_b.y() / units::kMilliGalToMps2,
                     b.b_acc_b.z() / units::kMilliGalToMps2);
  }
  return s;
}

}  // namespace

void write_results(const std::filesystem::path& dir, const eval::JobResult& r,
                   const RunDescription& d) {
  if (d.kfgins) {
    std::vector<NavState> nav;
    nav.reserve(r.records.size());
    for (const auto& e : r.records) {
      nav.push_back(e.nav);
      nav.back().t_s = e.t_s;
    }
    write_file_atomic(dir / "NavResult.nav", kfgins_nav_text(nav, d.gps_origin_s));
    write_file_atomic(dir / "ImuErr.txt", kfgins_imu_err(r, d.gps_origin_s));
  }
  write_file_atomic(dir / "solution.csv", solution_csv(r));
  write_file_atomic(dir / "biases.csv", biases_csv(r));
  write_file_atomic(dir / "errors.csv", errors_csv(r));
  write_file_atomic(dir / "solution.geojson", geojson(r, d));
  write_file_atomic(dir / "solution.kml", kml(r, d));
  if (!r.study.empty()) {
    write_file_atomic(dir / "outage_study.csv", study_csv(r));
    write_file_atomic(dir / "outage_curves.csv", curves_csv(r));
  }
  nlohmann::json j = summary_json(r, d);
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");
  write_file_atomic(dir / "summary.md", summary_text(r, d));
}

}  // namespace dkf::io
