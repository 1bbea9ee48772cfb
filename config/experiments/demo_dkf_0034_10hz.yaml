# The demo (scripts/demo.sh): experiments 1 and 2 of the deep Kalman filter, fast preset only, on KITTI 2011_10_03_drive_0034 at 10 Hz:
# train on the first 60 % of the drive (its last 15 % for validation), test on the remaining 40 %. The
# EKF settings are the validation-chosen position-only ones (the paper's GNSS positions only, Eq. A3); the
# `fast` preset was chosen on drive 2011_10_03_drive_0027 (dkf_0027_10hz_validation.yaml), not on this one.
data:
  format: kitti_oxts
  path: data/kitti/raw_sync/2011_10_03_drive_0034_oxts
  gnss_sigma_m: [0.05, 0.05, 0.1]
imu: {arw_deg_sqrt_h: 3.0, vrw_mps_sqrt_h: 3.0, gyro_bias_deg_h: 2.0, acc_bias_mgal: 50}
filter: {gnss_velocity: false, drop_interpolated_imu: true, innovation_gate_chi2: 0}  # gate off: the figures of docs/dkf.md and docs/motion.md were measured without it
deep:
  preset: fast
  split: {train_fraction: 0.6, validation_fraction: 0.15, outage_lengths_s: [10, 20, 30, 60], outages_per_length: 10}
  variants:
    - {name: fast}                                   # LSTM 32, T = 10, position corrections, error inputs
output:
  dir: results/demo_dkf_0034_10hz
