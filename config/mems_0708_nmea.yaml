# config/mems_0708.yaml with the GNSS as a u-blox receiver would log it: NMEA 0183 (GGA RMC VTG GST),
# converted from the .pos with injected faults (scripts/receiver_drive.sh, docs/formats.md).
# The rtklibexplorer drive of 2025-07-08 (data/rtklibexplorer/README.md): a TDK ICM-45686 MEMS IMU
# (raw, 100 Hz) and a u-blox RTK solution at 4 Hz on a car. The IMU's mounting, its clock's offset
# and the initial state are estimated from the data (align: section, src/ins/alignment.hpp).
data:
  format: files
  imu:
    path: ../data/rtklibexplorer/drive_0708/imu_1934.csv   # ax,ay,az [g], gx,gy,gz [deg/s], tick [ms]
    format: csv
    csv:
      columns: {accel: [0, 1, 2], gyro: [3, 4, 5], time: 6}
      accel_unit: g
      gyro_unit: dps
      time_unit: ms
      time_source: rtklib_tag
  gnss:   # made from the .pos by scripts/receiver_drive.sh (dkf convert, with faults): run it first
    path: ../results/receivers_0708/gnss_1934_faults.nmea
    format: nmea
  reference:
    path: ../data/rtklibexplorer/drive_0708/gnss_1934_sf.pos
    format: rtklib_pos
    rtklib: {keep_quality: [fix]}
align:
  mounting: estimate          # from the drive itself (Wahba's problem on GNSS kinematics)
  imu_time_offset_s: estimate # vertical rate against the GNSS course rate
  min_speed_mps: 3.0
# Noise chosen on the training part only (outages ending before 325 s; docs/tuning/mems_0708_training_part.txt).
imu: {arw_deg_sqrt_h: 3.0, vrw_mps_sqrt_h: 0.2, gyro_bias_deg_h: 100, acc_bias_mgal: 5000, gyro_bias_tau_s: 300, acc_bias_tau_s: 300}
filter:
  innovation_gate_chi2: 16.27         # GNSS gate (chi-square 3 dof, p = 0.001) with re-acquisition of a drifting
  gnss_reacquire_drift_mps: 0.5      # INS: the defaults, chosen on the validation drives (docs/gnss-integrity.md)
  gnss_reacquire_after_s: 10
  gnss_downweight_below_chi2: 100    # beyond the gate but under this NIS: applied down-weighted (docs/gnss-integrity.md, section 9)
  gnss_adapt_tau_s: 10               # GNSS noise adapted from the innovations: without it 18 % of the RTK fixes of the
                                     # training part (t < 325 s) are rejected, with it 1.2 % (docs/gnss-integrity.md)
  lever_arm_m: [0.0, -0.05, 0.0]
  init_sigma_att_deg: [2, 2, 5]
  init_sigma_vel_mps: [0.1, 0.1, 0.1]
# Outages on the test part only: after the 60 % split of the aligned run (344.6 s), as in the deep filter's experiment.
study: {lengths_s: [10, 20, 30], per_length: 10, first_start_s: 350}
output:
  dir: results/mems_0708_nmea
