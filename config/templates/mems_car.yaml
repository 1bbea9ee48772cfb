# A starting point for your own car: a MEMS IMU logged as CSV and a GNSS receiver's solution
# (docs/getting-started.md walks through every key). As shipped it runs on the embedded
# rtklibexplorer drive, so you can try it first:
#   dkf ekf -c config/templates/mems_car.yaml
# Then copy it next to your logs and change what the comments marked "YOURS" say.
data:
  format: files                         # one file per stream
  imu:
    path: ../../data/rtklibexplorer/drive_0708/imu_1934.csv   # YOURS: relative to this file
    format: csv
    csv:                                # YOURS: describe your logger's columns
      columns: {accel: [0, 1, 2], gyro: [3, 4, 5], time: 6}
      accel_unit: g                     # g | mps2
      gyro_unit: dps                    # dps | radps
      time_unit: ms                     # s | ms | us | ns
      time_source: rtklib_tag           # or: column (then time_base: gps | gps_sow | unix_gpst)
  gnss:
    path: ../../data/rtklibexplorer/drive_0708/gnss_1934_sf.pos  # YOURS: .pos, NMEA or UBX log
    format: rtklib_pos                  # rtklib_pos | nmea | ubx | kfgins | dkf
  # A reference to score against (optional; without it there are no errors and no outage study).
  reference:
    path: ../../data/rtklibexplorer/drive_0708/gnss_1934_sf.pos
    format: rtklib_pos
    rtklib: {keep_quality: [fix]}       # only RTK-fixed epochs count as truth
align:
  mounting: estimate                    # the IMU's attitude in the car, from the drive itself
  imu_time_offset_s: estimate           # the IMU clock against GNSS time
  min_speed_mps: 3.0
# YOURS: from 'dkf allan -c this.yaml -i static_log.csv' or the data sheet, then raised for the
# car's vibration (docs/getting-started.md, "The IMU's noise"). These values suit a consumer MEMS
# part in a car.
imu: {arw_deg_sqrt_h: 10.0, vrw_mps_sqrt_h: 0.2, gyro_bias_deg_h: 100, acc_bias_mgal: 5000, gyro_bias_tau_s: 300, acc_bias_tau_s: 300}
filter:
  lever_arm_m: [0.0, -0.05, 0.0]        # YOURS: the antenna from the IMU, m, forward-right-down
  init_sigma_att_deg: [2, 2, 5]
  nhc_sigma_mps: 0.2                    # a car does not slide sideways or jump: 0 turns it off
study: {lengths_s: [10, 20, 30], per_length: 10}   # simulated GNSS outages (needs a reference)
output:
  dir: results/mems_car
