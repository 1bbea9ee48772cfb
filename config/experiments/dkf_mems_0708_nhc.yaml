# With the non-holonomic constraint: experiments 1 and 2 of the deep Kalman filter on the MEMS drive: train on the first 60 % of the aligned
# run (its last 15 % validating), outages on the remaining 40 %. EKF noise chosen on the training part.
# The rtklibexplorer drive of 2025-07-08 (data/rtklibexplorer/README.md): a TDK ICM-45686 MEMS IMU
# (raw, 100 Hz) and a u-blox RTK solution at 4 Hz on a car. The IMU's mounting, its clock's offset
# and the initial state are estimated from the data (align: section, src/ins/alignment.hpp).
data:
  format: files
  imu:
    path: ../../data/rtklibexplorer/drive_0708/imu_1934.csv   # ax,ay,az [g], gx,gy,gz [deg/s], tick [ms]
    format: csv
    csv:
      columns: {accel: [0, 1, 2], gyro: [3, 4, 5], time: 6}
      accel_unit: g
      gyro_unit: dps
      time_unit: ms
      time_source: rtklib_tag
  gnss:
    path: ../../data/rtklibexplorer/drive_0708/gnss_1934_sf.pos
    format: rtklib_pos
  reference:
    path: ../../data/rtklibexplorer/drive_0708/gnss_1934_sf.pos
    format: rtklib_pos
    rtklib: {keep_quality: [fix]}
align:
  mounting: estimate          # from the drive itself (Wahba's problem on GNSS kinematics)
  imu_time_offset_s: estimate # vertical rate against the GNSS course rate
  min_speed_mps: 3.0
# Noise chosen on the training part only (outages ending before 325 s; docs/tuning/mems_0708_training_part.txt).
imu: {arw_deg_sqrt_h: 3.0, vrw_mps_sqrt_h: 0.2, gyro_bias_deg_h: 100, acc_bias_mgal: 5000, gyro_bias_tau_s: 300, acc_bias_tau_s: 300}
filter:
  innovation_gate_chi2: 0            # gate off: the figures of docs/dkf.md and docs/motion.md were measured without it
  lever_arm_m: [0.0, -0.05, 0.0]
  nhc_sigma_mps: 0.1
  init_sigma_att_deg: [2, 2, 5]
  init_sigma_vel_mps: [0.1, 0.1, 0.1]
deep:
  preset: fast
  split: {train_fraction: 0.6, validation_fraction: 0.15, outage_lengths_s: [10, 20, 30], outages_per_length: 10}
  variants:
    - {name: fast}                                   # LSTM 32, T = 10, position corrections, error inputs
    - {name: imu_inputs, inputs: errors+imu}
    - {name: increment_target, target: increment}
    - {name: smoother_targets, targets_from: smoother}
    - {name: posvel6, outputs: posvel6}
output:
  dir: results/dkf_mems_0708_nhc
