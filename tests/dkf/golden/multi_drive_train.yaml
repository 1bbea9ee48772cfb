# The multi-drive training that tests/python/test_multi_drive_training.py pins (issue 23): the `fast`
# variant of config/experiments/dkf_0034_10hz.yaml on three short KITTI 10 Hz drive spans given with
# several -d, cut to a few epochs so that it trains in about a second. Data paths are relative to the
# source tree; the test passes the drives with -d.
data:
  format: kitti_oxts
  path: data/kitti/raw_sync/2011_09_30_drive_0016_oxts
  gnss_sigma_m: [0.05, 0.05, 0.1]
imu: {arw_deg_sqrt_h: 3.0, vrw_mps_sqrt_h: 3.0, gyro_bias_deg_h: 2.0, acc_bias_mgal: 50}
filter: {gnss_velocity: false, drop_interpolated_imu: true, innovation_gate_chi2: 0}
deep:
  preset: fast
  split: {validation_fraction: 0.15}
  variants:
    - {name: fast, epochs: 4, patience: 0, seed: 7}
