# rtklibexplorer GNSS_IMU drive 2025-07-08 (README.md): raw MEMS IMU CSV timed through its RTKLIB
# time tags, the RTK solution as GNSS input and (fixes only) as reference. The paths are relative to
# this file's folder. Only the data section: add imu/filter/output sections for a run, or pass
# this file's data section on to your own configuration.
data:
  format: files
  imu:
    path: drive_0708/imu_1934.csv      # ax,ay,az [g], gx,gy,gz [deg/s], tick [ms]; no header
    format: csv
    csv:
      columns: {accel: [0, 1, 2], gyro: [3, 4, 5], time: 6}
      accel_unit: g
      gyro_unit: dps
      time_unit: ms
      time_source: rtklib_tag          # drive_0708/imu_1934.csv.tag
      axes: [-x, y, -z]                # file x back, y right, z up -> front-right-down
  gnss:
    path: drive_0708/gnss_1934_sf.pos
    format: rtklib_pos
  reference:
    path: drive_0708/gnss_1934_sf.pos
    format: rtklib_pos
    rtklib: {keep_quality: [fix]}
