// Mounting, IMU time offset and alignment from the data (ins/alignment.hpp), on the simulator's
// city drive whose IMU is turned into a known mounting and whose clock is offset by a known amount;
// the truth is exact, so the estimates must come back to within the GNSS noise's reach.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/units.hpp"
#include "ins/alignment.hpp"
#include "pipeline/prepare/whole_dataset.hpp"
#include "sim/scenarios.hpp"
#include "sim/simulate.hpp"

using namespace dkf;

namespace {

/// The simulated drive at 100 Hz with 4 Hz RTK-like fixes (1 cm, 2 cm up), as a MEMS unit mounted
/// with rpy (deg) in the vehicle and tagged offset_s late (its tags run ahead of GNSS time).
Dataset mounted_drive(const Vector3d& rpy_deg, double tag_offset_s) {
  sim::SimConfig cfg;
  cfg.profile = sim::city_drive();
  cfg.duration_s = 300.0;
  cfg.imu_rate_hz = 100.0;
  cfg.imu_kind = ImuSample::Kind::kRate;
  sim::GyroDatasheet g;
  sim::AccelDatasheet a;
  g.arw_deg_sqrt_h = 0.3;
  g.gm_sigma_deg_h = 20.0;
  g.gm_tau_s = 300.0;
  a.vrw_mps_sqrt_h = 0.1;
  a.gm_sigma_mg = 2.0;
  a.gm_tau_s = 300.0;
  cfg.imu.gyro = sim::gyro_from_datasheet(g);
  cfg.imu.accel = sim::accel_from_datasheet(a);
  cfg.gnss.rate_hz = 4.0;
  cfg.gnss.sigma_ned_m = Vector3d(0.01, 0.01, 0.02);
  Dataset ds = sim::simulate(cfg).data;
  // The IMU's axes are the vehicle's turned by C_bv: it measures C_bv^T times the vehicle's
  // vectors.
  const Matrix3d C_bv = dcm_from_euler(rpy_deg * units::kDegToRad);
  for (ImuSample& s : ds.imu) {
    s.gyro_b = C_bv.transpose() * s.gyro_b;
    s.accel_b = C_bv.transpose() * s.accel_b;
    s.t_s += tag_offset_s;
  }
  ds.reference_has_attitude = false;
  return ds;
}

double angle_between(const Matrix3d& A, const Matrix3d& B) {
  return Eigen::AngleAxisd(A * B.transpose()).angle();
}

}  // namespace

TEST(Alignment, LevelsFromSpecificForceAtRest) {
  const Vector3d rpy(0.1, -0.2, 1.0);
  const Matrix3d C_bn = dcm_from_euler(rpy);
  const Vector3d f_b = C_bn.transpose() * Vector3d(0, 0, -9.8);
  const Eigen::Vector2d rp = ins::level_from_specific_force(f_b);
  EXPECT_NEAR(rp.x(), 0.1, 1e-12);
  EXPECT_NEAR(rp.y(), -0.2, 1e-12);
}

TEST(Alignment, ImuIntegralMeansRatesAndIncrementsAlike) {
  std::vector<ImuSample> rate, inc;
  for (int k = 0; k <= 100; ++k) {
    ImuSample s;
    s.t_s = 0.01 * k;
    s.gyro_b = Vector3d(1.0, 2.0 * s.t_s, 0.0);  // linear in time: the trapezoid is exact
    s.accel_b = Vector3d(0.0, 0.0, -9.8);
    rate.push_back(s);
    ImuSample i = s;
    i.kind = ImuSample::Kind::kIncrement;
    const double t0 = s.t_s - 0.01;
    i.gyro_b = Vector3d(0.01, s.t_s * s.t_s - t0 * t0, 0.0);
    i.accel_b = Vector3d(0.0, 0.0, -0.098);
    if (k == 0) i.gyro_b.setZero(), i.accel_b.setZero();
    inc.push_back(i);
  }
  for (const auto* imu : {&rate, &inc}) {
    const ins::ImuIntegral I(*imu);
    Vector3d w, f;
    ASSERT_TRUE(I.mean(0.2, 0.6, w, f));
    EXPECT_NEAR(w.x(), 1.0, 1e-9);
    EXPECT_NEAR(w.y(), 0.8, 1e-9);  // mean of 2t over [0.2, 0.6]
    EXPECT_NEAR(f.z(), -9.8, 1e-9);
    EXPECT_FALSE(I.mean(0.5, 2.0, w, f));  // beyond the data
  }
}

TEST(Alignment, RecoversMountingAndTimeOffsetOnSimulatedDrive) {
  const Vector3d rpy_deg(179.3, -6.6, -174.6);  // upside down, pitched, turned: a real case
  const Dataset ds = mounted_drive(rpy_deg, 0.120);
  const ins::GnssKinematics kin = ins::gnss_kinematics(ds.gnss);
  ins::MountingOptions mo;
  const ins::MountingEstimate m0 = ins::estimate_mounting(ds.imu, kin, mo);
  const Matrix3d C_true = dcm_from_euler(rpy_deg * units::kDegToRad);
  // Even with the clock offset unknown the rotation is close ...
  EXPECT_LT(angle_between(m0.C_bv, C_true) * units::kRadToDeg, 1.5);
  const ins::TimeOffsetEstimate off = ins::estimate_imu_time_offset(ds.imu, kin, m0.C_bv);
  // ... the IMU's tags are 120 ms late, so -0.120 s must be added to them ...
  EXPECT_NEAR(off.offset_s, -0.120, 0.015);
  EXPECT_LT(off.rms_at_best_radps, off.rms_at_zero_radps);
  mo.imu_time_offset_s = off.offset_s;
  const ins::MountingEstimate m = ins::estimate_mounting(ds.imu, kin, mo);
  // ... and with the offset removed the mounting is recovered to a few tenths of a degree (the
  // track frame ignores the vehicle's own small roll and pitch against its path).
  const double err_deg = angle_between(m.C_bv, C_true) * units::kRadToDeg;
  std::printf("mounting error %.3f deg (%.3f without the offset); offset %.3f s; %zu epochs\n",
              err_deg, angle_between(m0.C_bv, C_true) * units::kRadToDeg, off.offset_s, m.epochs);
  EXPECT_LT(err_deg, 0.5);
}

TEST(Alignment, PrepareAlignsOnTheTrackAndStartsThere) {
  const Dataset raw = mounted_drive(Vector3d(0.0, 3.0, 90.0), 0.0);
  pipeline::PrepareOptions o;
  o.mounting = pipeline::PrepareOptions::Mounting::kEstimate;
  pipeline::PrepareReport rep;
  const Dataset ds = pipeline::prepare_dataset(raw, o, &rep);
  ASSERT_TRUE(ds.initial.has_value());
  ASSERT_TRUE(rep.alignment.has_value());
  // The initial state is the truth's at that time to within the track's approximation.
  const auto& truth = raw.reference;
  const auto it = std::lower_bound(truth.begin(), truth.end(), ds.initial->t_s,
                                   [](const NavState& s, double t) { return s.t_s < t; });
  ASSERT_NE(it, truth.end());
  const double yaw_err = wrap_pi(ds.initial->rpy().z() - it->rpy().z()) * units::kRadToDeg;
  EXPECT_LT(std::abs(yaw_err), 1.0);
  EXPECT_LT((ds.initial->v_n - it->v_n).norm(), 0.1);
  EXPECT_EQ(ds.notes.size(), 2u);  // mounting, alignment
}

TEST(Alignment, ClearErrorsWhenTheVehicleDoesNotMove) {
  std::vector<ImuSample> imu(200);
  std::vector<GnssFix> gnss(40);
  for (std::size_t k = 0; k < imu.size(); ++k) imu[k].t_s = 0.05 * static_cast<double>(k);
  for (std::size_t k = 0; k < gnss.size(); ++k) {
    gnss[k].t_s = 0.25 * static_cast<double>(k);
    gnss[k].lat_rad = 0.7;
  }
  const ins::GnssKinematics kin = ins::gnss_kinematics(gnss);
  EXPECT_THROW(ins::estimate_mounting(imu, kin), InputError);
  EXPECT_THROW(ins::estimate_imu_time_offset(imu, kin, Matrix3d::Identity()), InputError);
  EXPECT_THROW(ins::align_on_track(imu, gnss, kin, Vector3d::Zero()), InputError);
}
