# The city drive with an industrial-grade MEMS IMU (every error term of the preset, docs/simulator.md),
# 1 Hz GNSS with a lever arm and two outages.
#   dkf simulate --config config/sim/city_industrial.yaml --out /tmp/sim_city
name: city_industrial
seed: 1
profile: ../profiles/city.yaml
imu:
  rate_hz: 100
  output: increments
  grade: industrial_mems
gnss:
  rate_hz: 1
  sigma_ned_m: [0.5, 0.5, 1.0]
  lever_arm_b_m: [0.8, -0.3, -1.2]
  outages:
    - {start_s: 200, duration_s: 30}
    - {start_s: 420, duration_s: 60}
