# Hidden-variable data set for the learned model (issue 5; docs/simulator.md, "Hidden-variable data set").
# An IMU whose white noise and Gauss-Markov biases are exactly what the EKF models, plus a temperature-driven
# bias (warm-up after power-on, slow changes, non-linear curve with hysteresis) that no Gauss-Markov model
# describes. Drives 1-3 are for training, drive "test" is held out (different seed, ambient and noise).
#   dkf simulate --config config/sim/hidden_variable_drive2.yaml --out results/sim/hidden_variable_drive2
#   dkf simulate --config config/sim/hidden_variable_drive2.yaml --outage-eval 10,30,60
name: hidden_variable_drive2
seed: 2
profile: ../profiles/highway.yaml
repeat: 2
duration_s: 1800
imu:
  rate_hz: 100
  output: increments
  gyro: {arw_deg_sqrt_h: 0.15, gm_sigma_deg_h: 3.0, gm_tau_s: 1000}
  accel: {vrw_mps_sqrt_h: 0.03, gm_sigma_mg: 0.15, gm_tau_s: 1000}
thermal:
  sensitivity: industrial_mems
  ambient_C: 28
  warmup_rise_K: 15
  warmup_tau_s: 900
  time_since_power_on_s: 0
  drift_amplitude_K: 4.0
  drift_period_min_s: 300
  drift_period_max_s: 1200
  hysteresis_K: 3.0
  reference_C: 30.0
gnss:
  rate_hz: 1
  sigma_ned_m: [0.5, 0.5, 1.0]
  lever_arm_b_m: [0.8, -0.3, -1.2]
