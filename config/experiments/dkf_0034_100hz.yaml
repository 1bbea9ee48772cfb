# Experiments 1 and 2 (and the ablation) of the deep Kalman filter on KITTI 2011_10_03_drive_0034 at 100 Hz (GNSS and the model at 10 Hz):
# train on the first 60 % of the drive (its last 15 % for validation), test on the remaining 40 %. The
# EKF settings are the validation-chosen position-only ones (the paper's GNSS positions only, Eq. A3); the
# `fast` preset was chosen on drive 2011_10_03_drive_0027 (dkf_0027_10hz_validation.yaml), not on this one.
data:
  format: kitti_csv
  path: data/kitti/extract_100hz/2011_10_03_drive_0034_extract.csv
  gnss_rate_hz: 10
  gnss_sigma_m: [0.1, 0.1, 0.2]
imu: {arw_deg_sqrt_h: 1.0, vrw_mps_sqrt_h: 3.0, gyro_bias_deg_h: 2.0, acc_bias_mgal: 50}
filter: {gnss_velocity: false, drop_interpolated_imu: false, innovation_gate_chi2: 0}  # gate off: the figures of docs/dkf.md and docs/motion.md were measured without it
deep:
  preset: fast
  split: {train_fraction: 0.6, validation_fraction: 0.15, outage_lengths_s: [10, 20, 30, 60], outages_per_length: 10}
  variants:
    - {name: fast}                                   # LSTM 32, T = 10, position corrections, error inputs
    - {name: smoother_targets, targets_from: smoother}   # targets from the RTS smoother (filter/rts_smoother.hpp)
    - {name: imu_inputs, inputs: errors+imu}
    - {name: nll_sigma, loss: gaussian_nll}
output:
  dir: results/dkf_0034_100hz
