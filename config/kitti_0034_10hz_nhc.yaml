# EKF with the non-holonomic constraint on KITTI 2011_10_03_drive_0034 (the paper's drive), 10 Hz sync folder.
# Noise settings chosen on the validation drives 2011_10_03_drive_0027 and 2011_09_30_drive_0018 (never on
# 0034) with tools/tune_ekf.py; the grids and scores are in docs/tuning/. Keys: docs/configuration.md.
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
  innovation_gate_chi2: 16.27         # GNSS gate (chi-square 3 dof, p = 0.001) with re-acquisition of a drifting
  gnss_reacquire_drift_mps: 0.5      # INS: the defaults, chosen on the validation drives (docs/gnss-integrity.md)
  gnss_reacquire_after_s: 10
  gnss_downweight_below_chi2: 100    # beyond the gate but under this NIS: applied down-weighted (docs/gnss-integrity.md, section 9)
  nhc_sigma_mps: 0.3                 # non-holonomic constraint, chosen on the validation drives (0.03-1.0 tried)
  gnss_velocity: true                # also the OXTS velocity (vel_accuracy): better on validation
  init_sigma_pos_m: 0.5
  init_sigma_vel_mps: 0.1
  init_sigma_att_deg: [0.5, 0.5, 2.0]
  max_imu_gap_s: 0.25
  drop_interpolated_imu: true        # the sync folders fill 100 Hz dropouts with interpolated frames
outages:
  list: [[100, 30], [250, 30]]       # shown in the trajectory plot
study:
  lengths_s: [10, 20, 30, 60]
  per_length: 10
  first_start_s: 30
# The constraint's noise from the shipped 10 Hz car model (models/kitti_car_10hz.md) instead of the fixed
# sigma above: it lowered the outage medians on the validation drive 2011_10_03_drive_0047 (30 s: 2.34 against
# 3.82 m; scripts/shipped_model_check.sh). 0034 is one of the model's eight training drives, so this
# configuration's figures on 0034 are in-sample; held out, in the leave-one-out fold that tests 0034, the
# same recipe gave 30 / 60 s medians of 2.81 / 5.65 m against 4.65 / 8.36 m (docs/results/motion_loo.json).
motion:
  model: kitti_car_10hz
output:
  dir: results/kitti_0034_10hz_nhc
