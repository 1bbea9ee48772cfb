# Template for the learned-motion experiments (docs/motion.md) on the KITTI 10 Hz sync folders (data/kitti/raw_sync): the
# drive is given with -d / --train / --val. IMU and filter noise as in config/kitti_0034_*_nhc.yaml
# (chosen there on drives 2011_10_03_drive_0027 and 2011_09_30_drive_0018; in the leave-one-out
# folds that test those two drives this is stated as a caveat in docs/motion.md).
data:
  format: kitti_oxts
  path: data/kitti/raw_sync/2011_10_03_drive_0034_oxts
  gnss_sigma_m: [0.1, 0.1, 0.2]      # floor under the OXTS pos_accuracy (10 Hz) / the sigma used (100 Hz)

imu:                                 # OXTS RT3003 data sheet: ARW 0.2 deg/sqrt(h), VRW 0.05 m/s/sqrt(h); the
  arw_deg_sqrt_h: 3.0                # larger values absorb the data's unmodelled errors (time lag, reference
  vrw_mps_sqrt_h: 1.0                # inconsistency: data/kitti/extract_100hz/NOTES-consistency.md)
  gyro_bias_deg_h: 2.0
  acc_bias_mgal: 50
  gyro_bias_tau_s: 3600
  acc_bias_tau_s: 3600
  gyro_lag_s: 0.0                    # re-timing the gyro by the 55 ms measured with 'dkf lag' did not help on validation
filter:
  innovation_gate_chi2: 0            # gate off: the figures of docs/dkf.md and docs/motion.md were measured without it
  nhc_sigma_mps: 0.0                 # off here: the leave-one-out script chooses it per fold on the validation drive (--nhc)
  gnss_velocity: true                # also the OXTS velocity (vel_accuracy): better on validation
  init_sigma_pos_m: 0.5
  init_sigma_vel_mps: 0.1
  init_sigma_att_deg: [0.5, 0.5, 2.0]
  max_imu_gap_s: 0.25
  drop_interpolated_imu: true        # the sync folders fill 100 Hz dropouts with interpolated frames
study:
  lengths_s: [10, 20, 30, 60]
  per_length: 10
  first_start_s: 30
output:
  dir: results/motion/run
