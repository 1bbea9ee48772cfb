#include "pipeline/prepare/whole_dataset.hpp"

#include <fmt/format.h>

#include "common/units.hpp"

namespace dkf::pipeline {

Dataset prepare_dataset(Dataset ds, const PrepareOptions& opt, PrepareReport* report) {
  PrepareReport rep;
  const bool track = opt.align == PrepareOptions::Align::kTrack ||
                     (opt.align == PrepareOptions::Align::kAuto && !ds.reference_has_attitude);
  if (opt.mounting == PrepareOptions::Mounting::kNone && !opt.estimate_time_offset &&
      opt.imu_time_offset_s == 0.0 && !track) {
    if (report) *report = rep;
    return ds;
  }
  const ins::GnssKinematics kin = ins::gnss_kinematics(ds.gnss);
  Matrix3d C_bv = Matrix3d::Identity();
  double offset = opt.imu_time_offset_s;
  // The gyro bias at rest sharpens both fits (it is ~1 % of a turn rate for a MEMS gyro).
  Vector3d bias_b = Vector3d::Zero();
  if (const auto rest = ins::initial_static_interval(ds.imu, kin)) bias_b = rest->mean_omega_b;
  if (opt.mounting == PrepareOptions::Mounting::kGiven) {
    C_bv = dcm_from_euler(opt.mounting_rpy_rad);
  } else if (opt.mounting == PrepareOptions::Mounting::kEstimate) {
    // Mounting first at the configured offset, then the offset with that mounting, then the
    // mounting again at the estimated offset (the two barely interact: one round suffices).
    ins::MountingOptions mo;
    mo.min_speed_mps = opt.min_speed_mps;
    mo.gyro_bias_b = bias_b;
    mo.imu_time_offset_s = offset;
    C_bv = ins::estimate_mounting(ds.imu, kin, mo).C_bv;
    if (opt.estimate_time_offset) {
      rep.time_offset = ins::estimate_imu_time_offset(ds.imu, kin, C_bv, opt.max_time_offset_s,
                                                      0.005, opt.min_speed_mps);
      offset = rep.time_offset->offset_s;
      mo.imu_time_offset_s = offset;
    }
    rep.mounting = ins::estimate_mounting(ds.imu, kin, mo);
    C_bv = rep.mounting->C_bv;
    const Vector3d rpy = rep.mounting->rpy_rad * units::kRadToDeg;
    ds.notes.push_back(fmt::format(
        "IMU mounting estimated from {} moving GNSS epochs: roll {:.2f}, pitch {:.2f}, yaw {:.2f} "
        "deg (IMU in the vehicle frame; fit residual {:.3f} m/s^2, {:.4f} rad/s)",
        rep.mounting->epochs, rpy.x(), rpy.y(), rpy.z(), rep.mounting->rms_f_mps2,
        rep.mounting->rms_w_radps));
  }
  if (opt.estimate_time_offset && !rep.time_offset) {
    rep.time_offset = ins::estimate_imu_time_offset(ds.imu, kin, C_bv, opt.max_time_offset_s, 0.005,
                                                    opt.min_speed_mps);
    offset = rep.time_offset->offset_s;
  }
  if (rep.time_offset)
    ds.notes.push_back(fmt::format(
        "IMU time offset estimated: {:+.3f} s added to the IMU's tags (turn-rate residual {:.4f} "
        "rad/s at 0, {:.4f} at the offset; {} epochs)",
        offset, rep.time_offset->rms_at_zero_radps, rep.time_offset->rms_at_best_radps,
        rep.time_offset->epochs));
  else if (offset != 0.0)
    ds.notes.push_back(fmt::format("IMU time offset {:+.3f} s added to the IMU's tags", offset));
  rep.applied_time_offset_s = offset;
  ds.imu = ins::to_vehicle_frame(ds.imu, C_bv, offset);
  if (track) {
    rep.alignment = ins::align_on_track(ds.imu, ds.gnss, kin, opt.lever_arm_b_m, opt.min_speed_mps);
    ds.initial = rep.alignment->state;
    ds.initial_bias = rep.alignment->bias;
    const Vector3d rpy = ds.initial->rpy() * units::kRadToDeg;
    const Vector3d b = ds.initial_bias.b_gyro_b * units::kRadToDeg;
    ds.notes.push_back(fmt::format(
        "aligned on the GNSS track at t = {:.2f} s: roll {:.2f}, pitch {:.2f}, yaw {:.2f} deg, "
        "speed {:.2f} m/s; gyro bias from rest {}: {:.3f} {:.3f} {:.3f} deg/s",
        ds.initial->t_s, rpy.x(), rpy.y(), rpy.z(), ds.initial->v_n.norm(),
        rep.alignment->rest ? fmt::format("{:.1f}..{:.1f} s", rep.alignment->rest->t_begin_s,
                                          rep.alignment->rest->t_end_s)
                            : std::string("(no rest at the start: zero)"),
        b.x(), b.y(), b.z()));
  }
  if (report) *report = rep;
  return ds;
}

bool needs_whole_dataset(const PrepareOptions& opt) {
  return opt.mounting != PrepareOptions::Mounting::kNone || opt.estimate_time_offset ||
         opt.imu_time_offset_s != 0.0 || opt.align == PrepareOptions::Align::kTrack;
}

}  // namespace dkf::pipeline
