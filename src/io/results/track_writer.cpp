#include "io/results/track_writer.hpp"

#include <fmt/format.h>

#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/units.hpp"

namespace dkf::io {

using units::kRadToDeg;

void TrackFeatures::start_run(bool outage, const TrackPoint& p) {
  open_ = true;
  outage_ = outage;
  first_ = last_ = p;
  n_ = 1;
  written_ = 1;
  begin(outage, p);
}

void TrackFeatures::add(const filter::EpochRecord& e, bool outage) {
  const TrackPoint p{e.t_s, e.nav.lon_rad * kRadToDeg, e.nav.lat_rad * kRadToDeg, e.nav.h_m};
  if (!open_) {
    start_run(outage, p);
    return;
  }
  if (outage != outage_) {
    const TrackPoint prev = last_;
    end(outage_, first_, last_, n_, written_);
    start_run(outage, prev);
  }
  if (n_ % step_ == 0) {
    point(p);
    ++written_;
  }
  ++n_;
  last_ = p;
}

void TrackFeatures::close() {
  if (open_) end(outage_, first_, last_, n_, written_);
  open_ = false;
}

// --- GeoJSON: the bytes nlohmann::json's dump() gives for the whole collection (keys sorted),
// written feature by feature: {"features":[{"geometry":{"coordinates":[...],"type":"LineString"},
// "properties":{...},"type":"Feature"},...],"type":"FeatureCollection"}.

namespace {
void append_json_point(std::string& s, const TrackPoint& p) {
  s += nlohmann::json::array({p.lon_deg, p.lat_deg, p.h_m}).dump();
}
}  // namespace

GeoJsonTrackWriter::GeoJsonTrackWriter(const std::filesystem::path& file, std::string filter_name,
                                       std::size_t point_step)
    : TrackFeatures(point_step), out_(file), filter_name_(std::move(filter_name)) {
  out_.buffer() += "{\"features\":[";
}

void GeoJsonTrackWriter::begin(bool, const TrackPoint& first) {
  std::string& s = out_.buffer();
  if (features_++ > 0) s += ',';
  s += "{\"geometry\":{\"coordinates\":[";
  append_json_point(s, first);
}

void GeoJsonTrackWriter::point(const TrackPoint& p) {
  std::string& s = out_.buffer();
  s += ',';
  append_json_point(s, p);
  out_.maybe_flush();
}

void GeoJsonTrackWriter::end(bool outage, const TrackPoint& first, const TrackPoint& last,
                             std::size_t n_points, std::size_t n_written) {
  std::string& s = out_.buffer();
  // A line needs two points: a thinned short run still gets its last one.
  if (n_written < 2 && n_points >= 2) {
    s += ',';
    append_json_point(s, last);
  }
  const nlohmann::json props = {{"kind", outage ? "gnss_outage" : "gnss"},
                                {"filter", filter_name_},
                                {"start_s", first.t_s},
                                {"end_s", last.t_s}};
  s += "],\"type\":\"LineString\"},\"properties\":";
  s += props.dump();
  s += ",\"type\":\"Feature\"}";
}

AtomicFileWriter& GeoJsonTrackWriter::finish() {
  if (!finished_) {
    close();
    out_.buffer() += "],\"type\":\"FeatureCollection\"}\n";
    finished_ = true;
  }
  return out_;
}

void GeoJsonTrackWriter::commit() {
  finish().commit();
}

// --- KML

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

namespace {
void append_kml_point(std::string& s, const TrackPoint& p) {
  fmt::format_to(std::back_inserter(s), "{:.9f},{:.9f},{:.3f}\n", p.lon_deg, p.lat_deg, p.h_m);
}
}  // namespace

KmlTrackWriter::KmlTrackWriter(const std::filesystem::path& file, const std::string& filter_name,
                               const std::string& dataset, std::size_t point_step)
    : TrackFeatures(point_step), out_(file) {
  std::string& s = out_.buffer();
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml "
       "xmlns=\"http://www.opengis.net/kml/2.2\"><Document>\n";
  s += fmt::format("<name>{} on {}</name>\n", xml_escape(filter_name), xml_escape(dataset));
  s += "<Style id=\"gnss\"><LineStyle><color>ff404040</color><width>2</width></LineStyle></"
       "Style>\n";
  s += "<Style "
       "id=\"outage\"><LineStyle><color>ff0000ff</color><width>4</width></LineStyle></Style>\n";
}

void KmlTrackWriter::begin(bool, const TrackPoint& first) {
  coords_.clear();
  append_kml_point(coords_, first);
}

KmlTrackWriter::~KmlTrackWriter() {
  if (spill_) std::fclose(spill_);
}

void KmlTrackWriter::point(const TrackPoint& p) {
  append_kml_point(coords_, p);
  if (coords_.size() >= kSpillBytes) spill();
}

void KmlTrackWriter::spill() {
  if (!spill_) spill_ = std::tmpfile();
  if (!spill_ || std::fwrite(coords_.data(), 1, coords_.size(), spill_) != coords_.size())
    throw std::runtime_error("solution.kml: cannot write the temporary file of a long feature");
  coords_.clear();
}

void KmlTrackWriter::end(bool outage, const TrackPoint& first, const TrackPoint& last, std::size_t,
                         std::size_t) {
  std::string& s = out_.buffer();
  fmt::format_to(std::back_inserter(s),
                 "<Placemark><name>{} {:.1f}-{:.1f} s</name><styleUrl>#{}</styleUrl><LineString>"
                 "<altitudeMode>absolute</altitudeMode><coordinates>\n",
                 outage ? "GNSS outage" : "GNSS", first.t_s, last.t_s, outage ? "outage" : "gnss");
  if (spill_) {
    std::rewind(spill_);
    char chunk[1 << 16];
    std::size_t n;
    while ((n = std::fread(chunk, 1, sizeof chunk, spill_)) > 0) {
      out_.buffer().append(chunk, n);
      out_.maybe_flush();
    }
    std::fclose(spill_);
    spill_ = nullptr;
  }
  // In pieces, so that the file's buffer never has to grow past its chunk to take them.
  for (std::size_t at = 0; at < coords_.size(); at += AtomicFileWriter::kChunkBytes) {
    s.append(coords_, at, AtomicFileWriter::kChunkBytes);
    out_.maybe_flush();
  }
  s += "</coordinates></LineString></Placemark>\n";
  coords_.clear();
  out_.maybe_flush();
}

AtomicFileWriter& KmlTrackWriter::finish() {
  if (!finished_) {
    close();
    out_.buffer() += "</Document></kml>\n";
    finished_ = true;
  }
  return out_;
}

void KmlTrackWriter::commit() {
  finish().commit();
}

}  // namespace dkf::io
