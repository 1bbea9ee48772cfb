# Experiments 1 and 2 of the deep Kalman filter on KITTI 2011_10_03_drive_0034 at 10 Hz: train on the first
# 60 % of the drive (its last 15 % for validation), test on the remaining 40 %.
data:
  format: kitti_oxts
  path: data/kitti/raw_sync/2011_10_03_drive_0034_oxts
  gnss_sigma_m: [0.1, 0.1, 0.2]
imu: {arw_deg_sqrt_h: 1.0, vrw_mps_sqrt_h: 1.0, gyro_bias_deg_h: 2.0, acc_bias_mgal: 50}
filter: {gnss_velocity: false, drop_interpolated_imu: true}   # the paper's GNSS positions only
deep:
  preset: fast
  split: {train_fraction: 0.6, validation_fraction: 0.15, outage_lengths_s: [10, 20, 30, 60], outages_per_length: 10}
  variants:
    - {name: lstm_T10, cell: lstm, sequence_length: 10}
output:
  dir: results/dkf_0034_10hz
