# VALIDATION experiment for choosing the deep filter's variant and the `fast` preset: KITTI
# 2011_10_03_drive_0027 (not the test drive 0034), trained on its first 60 %, outages on its last 40 %.
data:
  format: kitti_oxts
  path: data/kitti/raw_sync/2011_10_03_drive_0027_oxts
  gnss_sigma_m: [0.1, 0.1, 0.2]
imu: {arw_deg_sqrt_h: 1.0, vrw_mps_sqrt_h: 1.0, gyro_bias_deg_h: 2.0, acc_bias_mgal: 50}
filter: {gnss_velocity: false, drop_interpolated_imu: true, innovation_gate_chi2: 0}  # gate off: the figures of docs/dkf.md and docs/motion.md were measured without it
deep:
  preset: fast
  split: {train_fraction: 0.6, validation_fraction: 0.15, outage_lengths_s: [10, 20, 30, 60], outages_per_length: 10}
  variants:
    - {name: nav9_err, outputs: nav9, inputs: errors}
    - {name: nav9_imu, outputs: nav9, inputs: errors+imu}
    - {name: posvel6_err, outputs: posvel6, inputs: errors}
    - {name: posvel6_imu, outputs: posvel6, inputs: errors+imu}
    - {name: pos3_err, outputs: pos3, inputs: errors}
    - {name: pos3_imu, outputs: pos3, inputs: errors+imu}
    - {name: pos3_imu_incr, outputs: pos3, inputs: errors+imu, target: increment}
    - {name: pos3_imu_rnn, outputs: pos3, inputs: errors+imu, cell: rnn}
    - {name: pos3_imu_gru, outputs: pos3, inputs: errors+imu, cell: gru}
    - {name: pos3_imu_T20, outputs: pos3, inputs: errors+imu, sequence_length: 20}
    - {name: pos3_imu_h64, outputs: pos3, inputs: errors+imu, hidden: [64]}
    # Targets from the RTS smoother instead of the filter (added in session 2; the preset was fixed before).
    - {name: pos3_err_smoother, outputs: pos3, inputs: errors, targets_from: smoother}
    - {name: pos3_imu_smoother, outputs: pos3, inputs: errors+imu, targets_from: smoother}
    - {name: nav9_err_smoother, outputs: nav9, inputs: errors, targets_from: smoother}
output:
  dir: results/dkf_0027_10hz_validation
