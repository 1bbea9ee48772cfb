# The rtklibexplorer walk of 2025-08-28 (data/rtklibexplorer/README.md): the same MEMS IMU as the
# drive of config/mems_0708.yaml (raw, ~166 Hz) carried by a pedestrian, GNSS from the u-blox log.
data:
  format: files
  imu:
    path: ../data/rtklibexplorer/walk_0827/imu_1730.csv   # ax,ay,az [g], gx,gy,gz [deg/s], tick [ms]
    format: csv
    csv:
      columns: {accel: [0, 1, 2], gyro: [3, 4, 5], time: 6}
      accel_unit: g
      gyro_unit: dps
      time_unit: ms
      time_source: rtklib_tag
      skip_malformed_lines: true   # the first and last lines are cut short
      axes: [-x, y, -z]
  gnss:
    path: ../data/rtklibexplorer/walk_0827/gnss_1730.ubx   # the NMEA sentences of the same log
    format: nmea
  reference:   # the receiver's RTK fixes (the .pos heights are above mean sea level: not comparable)
    path: ../data/rtklibexplorer/walk_0827/gnss_1730.ubx
    format: ubx
    ubx: {keep_quality: [fix]}
align:
  mounting: estimate
  min_speed_mps: 0.8
# Not tuned on the walk: the noise config/mems_0708.yaml had before its re-tuning (ARW 3, GNSS noise
# adaptation). With today's mems_0708 noise (ARW 10, no adaptation) the 10 s outage ends grow from a median of
# 2.5 m to 3.3 m on this walk (3 outages per length: a small sample).
# The mounting estimate needs min_speed_mps below the walker's ~1 m/s (384 epochs at 0.8); with mounting none
# the run diverges (the IMU sits at ~106 deg yaw to the walking direction).
imu: {arw_deg_sqrt_h: 3.0, vrw_mps_sqrt_h: 0.2, gyro_bias_deg_h: 100, acc_bias_mgal: 5000, gyro_bias_tau_s: 300, acc_bias_tau_s: 300}
filter:
  innovation_gate_chi2: 16.27
  gnss_reacquire_drift_mps: 0.5
  gnss_reacquire_after_s: 10
  gnss_downweight_below_chi2: 100
  gnss_adapt_tau_s: 10
  init_sigma_att_deg: [2, 2, 5]
  init_sigma_vel_mps: [0.1, 0.1, 0.1]
study: {lengths_s: [5, 10], per_length: 3, first_start_s: 40}
output:
  dir: results/walk_0827_nmea
