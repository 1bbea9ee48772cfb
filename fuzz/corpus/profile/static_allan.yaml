# Six hours at rest with the consumer MEMS preset, for 'dkf allan':
#   dkf simulate --config config/sim/static_allan.yaml --out /tmp/static && dkf allan --imu /tmp/static/imu.csv
name: static_allan
seed: 5
profile:
  name: static
  start: {lat_deg: 49.0069, lon_deg: 8.4037, h_m: 115.0, yaw_deg: 0.0}
  segments:
    - stop: {dwell_s: 21600}
imu:
  rate_hz: 10
  grade: consumer_mems
gnss:
  enabled: false
