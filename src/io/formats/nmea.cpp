#include "io/formats/nmea.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "common/error.hpp"
#include "common/units.hpp"
#include "io/formats/ubx.hpp"

namespace dkf::io {

namespace {

constexpr double kKmhToMps = 1000.0 / 3600.0;
constexpr long kMsPerDay = 86400000;

// A field that does not parse: the sentence is counted as bad_fields and ignored.
struct BadField {};

std::vector<std::string_view> fields_of(std::string_view body) {
  std::vector<std::string_view> f;
  std::size_t start = 0;
  while (true) {
    const std::size_t c = body.find(',', start);
    f.push_back(
        body.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start));
    if (c == std::string_view::npos) break;
    start = c + 1;
  }
  return f;
}

std::string_view at(const std::vector<std::string_view>& f, std::size_t i) {
  return i < f.size() ? f[i] : std::string_view();
}

// A finite number, nullopt for an empty field (NMEA leaves unknown values empty).
std::optional<double> number(std::string_view s) {
  if (s.empty()) return std::nullopt;
  if (s.size() > 32) throw BadField{};
  const std::string text(s);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) throw BadField{};
  return v;
}

double required(std::string_view s) {
  const auto v = number(s);
  if (!v) throw BadField{};
  return *v;
}

// hhmmss.sss -> ms of the day.
long time_of_day_ms(std::string_view s) {
  if (s.size() < 6) throw BadField{};
  for (std::size_t i = 0; i < 6; ++i)
    if (s[i] < '0' || s[i] > '9') throw BadField{};
  const int h = (s[0] - '0') * 10 + (s[1] - '0');
  const int m = (s[2] - '0') * 10 + (s[3] - '0');
  const double sec = required(s.substr(4));
  if (h > 23 || m > 59 || sec < 0.0 || sec >= 61.0) throw BadField{};
  return (h * 3600L + m * 60L) * 1000L + std::lround(sec * 1000.0);
}

// ddmm.mmmm / dddmm.mmmm with its hemisphere -> degrees.
double angle_deg(std::string_view value, std::string_view hemisphere, char positive, char negative,
                 double limit) {
  const double v = required(value);
  if (v < 0.0) throw BadField{};
  const double deg = std::floor(v / 100.0);
  const double min = v - 100.0 * deg;
  if (min >= 60.0) throw BadField{};
  const double d = deg + min / 60.0;
  if (d > limit || hemisphere.size() != 1) throw BadField{};
  if (hemisphere[0] == positive) return d;
  if (hemisphere[0] == negative) return -d;
  throw BadField{};
}

int two_digits(std::string_view s, std::size_t i) {
  if (s[i] < '0' || s[i] > '9' || s[i + 1] < '0' || s[i + 1] > '9') throw BadField{};
  return (s[i] - '0') * 10 + (s[i + 1] - '0');
}

// RMC's ddmmyy; years 80..99 are 19xx (GPS began in 1980).
std::optional<CivilDate> rmc_date(std::string_view s) {
  if (s.empty()) return std::nullopt;
  if (s.size() != 6) throw BadField{};
  const int yy = two_digits(s, 4);
  const CivilDate d{yy >= 80 ? 1900 + yy : 2000 + yy, two_digits(s, 2), two_digits(s, 0)};
  if (!valid_date(d)) throw BadField{};
  return d;
}

int gga_quality_to_q(int gga) {
  switch (gga) {
    case 4:
      return 1;
    case 5:
      return 2;
    case 2:
      return 4;
    case 1:
    case 3:
      return 5;
    default:
      return 0;  // 0 invalid, 6 estimated, 7 manual, 8 simulator: no fix
  }
}

}  // namespace

std::string nmea_sentence_type(std::string_view body) {
  const std::string_view address = body.substr(0, body.find(','));
  if (address.size() == 5 && address[0] != 'P') return std::string(address.substr(2));
  return std::string(address);
}

// A named namespace, not an anonymous one: NmeaDecoder::State (external linkage) holds an Epoch,
// and in a unity build GCC warns of a member of internal linkage (-Wsubobject-linkage).
namespace nmea_detail {

// The sentences of one time of day. Outside NmeaDecoder::State: clang cannot default-construct
// a nested struct with member initializers inside std::optional of the enclosing class.
struct Epoch {
  long tod_ms = -1;
  std::size_t offset = 0;
  bool gga = false;
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0;
  int gga_quality = 0, num_sats = 0;
  std::optional<double> hdop;
  std::optional<CivilDate> date;
  std::optional<Eigen::Vector2d> v_ne;       ///< from RMC or VTG
  double speed_no_course_mps = 0.0;          ///< a speed without course: v_ne 0 within this much
  std::optional<Eigen::Vector3d> sigma_ned;  ///< from GST
};

// Receivers leave the course empty when they stand (almost) still: the velocity is then 0 to
// within the speed they give.
void set_velocity(Epoch& e, double speed_mps, std::optional<double> course_deg) {
  if (speed_mps < 0.0) throw BadField{};
  if (course_deg) {
    const double c = *course_deg * units::kDegToRad;
    e.v_ne = Eigen::Vector2d(speed_mps * std::cos(c), speed_mps * std::sin(c));
    e.speed_no_course_mps = 0.0;
  } else {
    e.v_ne = Eigen::Vector2d::Zero();
    e.speed_no_course_mps = speed_mps;
  }
}

}  // namespace nmea_detail

using nmea_detail::Epoch;

struct NmeaDecoder::State {
  std::optional<Epoch> epoch;
  std::optional<CivilDate> date;  ///< of the last dated epoch (or the option)
  long date_tod_ms = -1;
};

NmeaDecoder::NmeaDecoder(const NmeaOptions& opt) : opt_(opt), s_(std::make_unique<State>()) {
  s_->date = opt.date;
}
NmeaDecoder::~NmeaDecoder() = default;

void NmeaDecoder::frame(std::uint8_t cls, std::uint8_t id, ReceiverData& out) {
  ++out.report.messages[ubx_message_name(cls, id)];
}

void NmeaDecoder::sentence(std::string_view body, std::size_t offset, ReceiverData& out) {
  ReceiverReport& rep = out.report;
  const std::string type = nmea_sentence_type(body);
  ++rep.messages[type];
  const bool timed = type == "GGA" || type == "RMC" || type == "GST" || type == "ZDA";
  if (!timed && type != "VTG") return;
  const auto f = fields_of(body);
  try {
    // A timed sentence of another time of day closes the epoch; VTG has no time and belongs to
    // the epoch of the sentences before it.
    long tod = -1;
    if (timed) {
      tod = time_of_day_ms(at(f, 1));
      if (s_->epoch && s_->epoch->tod_ms != tod) finish(out);
      if (!s_->epoch) {
        s_->epoch.emplace();
        s_->epoch->tod_ms = tod;
        s_->epoch->offset = offset;
      }
    } else if (!s_->epoch) {
      return;  // a VTG before any timed sentence: no epoch to join
    }
    Epoch& e = *s_->epoch;
    if (type == "GGA") {
      const double q = required(at(f, 6));
      if (q != std::floor(q) || q < 0 || q > 9) throw BadField{};
      e.gga_quality = static_cast<int>(q);
      if (e.gga_quality == 0) {  // no fix: the position fields are usually empty
        e.gga = true;
        return;
      }
      e.lat_deg = angle_deg(at(f, 2), at(f, 3), 'N', 'S', 90.0);
      e.lon_deg = angle_deg(at(f, 4), at(f, 5), 'E', 'W', 180.0);
      const double ns = number(at(f, 7)).value_or(0.0);
      if (ns < 0 || ns > 1000 || ns != std::floor(ns)) throw BadField{};
      e.num_sats = static_cast<int>(ns);
      e.hdop = number(at(f, 8));
      if (e.hdop && !(*e.hdop > 0.0 && *e.hdop < 100.0)) throw BadField{};
      // Ellipsoidal height = altitude above mean sea level + geoid separation (empty: 0, the
      // receiver then gives ellipsoidal heights in the altitude field).
      e.alt_m = required(at(f, 9)) + number(at(f, 11)).value_or(0.0);
      if (std::abs(e.alt_m) > 1e5) throw BadField{};
      e.gga = true;
      e.offset = offset;
    } else if (type == "RMC") {
      if (const auto d = rmc_date(at(f, 9))) e.date = d;
      const auto speed_kn = number(at(f, 7));
      const auto course = number(at(f, 8));
      if (at(f, 2) == "A" && speed_kn && !e.v_ne)
        set_velocity(e, *speed_kn * units::kKnotToMps, course);
    } else if (type == "ZDA") {
      const auto day = number(at(f, 2)), month = number(at(f, 3)), year = number(at(f, 4));
      if (day && month && year) {
        // Range before the casts: a double beyond int's range makes them undefined.
        if (!(*year >= 1980 && *year <= 2200 && *month >= 1 && *month <= 12 && *day >= 1 &&
              *day <= 31))
          throw BadField{};
        const CivilDate d{static_cast<int>(*year), static_cast<int>(*month),
                          static_cast<int>(*day)};
        if (!valid_date(d)) throw BadField{};
        e.date = d;
      }
    } else if (type == "VTG") {
      // NMEA 2.3+ form with unit letters; the speed in km/h has more digits than in knots.
      const auto course = number(at(f, 1));
      auto speed = number(at(f, 7));
      double to_mps = kKmhToMps;
      if (!speed) speed = number(at(f, 5)), to_mps = units::kKnotToMps;
      const bool void_mode = at(f, 9) == "N";
      if (speed && !void_mode) set_velocity(e, *speed * to_mps, course);
    } else if (type == "GST") {
      const auto sn = number(at(f, 6)), se = number(at(f, 7)), sd = number(at(f, 8));
      if (sn && se && sd) {
        if (*sn < 0 || *se < 0 || *sd < 0) throw BadField{};
        e.sigma_ned = Eigen::Vector3d(*sn, *se, *sd);
      }
    }
  } catch (const BadField&) {
    ++rep.bad_fields;
  }
}

void NmeaDecoder::finish(ReceiverData& out) {
  if (!s_->epoch) return;
  const Epoch e = *s_->epoch;
  s_->epoch.reset();
  ReceiverReport& rep = out.report;
  ++rep.epochs;
  // The date: this epoch's own, or the last one's (a day later when the time of day went back by
  // more than half a day: midnight passed).
  std::optional<CivilDate> date = e.date;
  if (!date && s_->date) {
    date = s_->date;
    if (s_->date_tod_ms >= 0 && e.tod_ms < s_->date_tod_ms - kMsPerDay / 2)
      date = date_from_gps_days(days_since_gps_epoch(*date) + 1);
  }
  if (date) s_->date = date, s_->date_tod_ms = e.tod_ms;
  if (!e.gga) {
    ++rep.without_position;
    return;
  }
  const int q = gga_quality_to_q(e.gga_quality);
  if (q == 0) {
    ++rep.no_fix;
    return;
  }
  if (!date) {
    ++rep.no_time;
    return;
  }
  const auto t = gps_seconds_from_utc(*date, e.tod_ms * 1e-3);
  if (!t) {
    ++rep.no_time;
    return;
  }
  Eigen::Vector3d sigma;
  if (e.sigma_ned) {
    sigma = *e.sigma_ned;
  } else if (e.hdop) {
    const double h = *e.hdop * opt_.uere_m;
    sigma = Eigen::Vector3d(h, h, h * opt_.vertical_ratio);
  } else {
    ++rep.no_sigma;
    return;
  }
  ++rep.count_by_quality[q];
  if (!out.fixes.empty() && !(*t > out.fixes.back().t_s)) {
    ++rep.not_after_previous;
    return;
  }
  if (!opt_.weights.keep[q]) {
    ++rep.dropped_by_quality;
    return;
  }
  GnssFix fix;
  fix.t_s = *t;
  fix.lat_rad = e.lat_deg * units::kDegToRad;
  fix.lon_rad = e.lon_deg * units::kDegToRad;
  fix.h_m = e.alt_m;
  fix.quality = q;
  const double factor = opt_.weights.quality_factor[q];
  fix.sigma_ned_m = sigma.cwiseMax(opt_.weights.floor_m) * factor;
  if (opt_.velocity == NmeaOptions::Velocity::kHorizontal && e.v_ne) {
    fix.v_n = Eigen::Vector3d(e.v_ne->x(), e.v_ne->y(), 0.0);
    const double sigma_h = std::max(opt_.sigma_v_h_mps, e.speed_no_course_mps);
    fix.sigma_v_mps =
        Eigen::Vector3d(sigma_h, sigma_h, opt_.sigma_v_d_mps).cwiseMax(opt_.weights.floor_v_mps) *
        factor;
  }
  out.fixes.push_back(fix);
  out.info.push_back({q, e.num_sats, e.offset});
}

ReceiverData read_nmea(const std::filesystem::path& file, const NmeaOptions& opt) {
  ReceiverData out;
  NmeaDecoder dec(opt);
  ReceiverScanner scanner(
      [&](std::uint8_t cls, std::uint8_t id, std::string_view, std::size_t) {
        dec.frame(cls, id, out);
      },
      [&](std::string_view body, std::size_t offset) { dec.sentence(body, offset, out); });
  scan_file(file, scanner);
  dec.finish(out);
  out.report.scan = scanner.report();
  out.report.fixes = out.fixes.size();
  if (out.fixes.empty())
    throw InputError(fmt::format("{}: no usable NMEA GGA fix ({})", file.string(),
                                 describe_receiver_report(out.report, "read")));
  return out;
}

}  // namespace dkf::io
