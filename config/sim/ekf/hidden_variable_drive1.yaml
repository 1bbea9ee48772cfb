# 'dkf ekf' on a simulated hidden-variable drive (config/sim/hidden_variable_*.yaml), with the filter told
# exactly the simulator's white-noise and Gauss-Markov parameters (what the thermal error is not).
#   dkf simulate --config config/sim/hidden_variable_drive1.yaml --out results/sim/hidden_variable_drive1
#   dkf ekf --config config/sim/ekf/hidden_variable_drive1.yaml --data results/sim/hidden_variable_drive1
data:
  format: dkf_csv
  path: results/sim/hidden_variable_drive1
imu:
  arw_deg_sqrt_h: 0.15
  vrw_mps_sqrt_h: 0.03
  gyro_bias_deg_h: 3.0
  acc_bias_mgal: 147.1     # 0.15 mg
  gyro_bias_tau_s: 1000
  acc_bias_tau_s: 1000
filter:
  lever_arm_m: [0.8, -0.3, -1.2]
study:
  lengths_s: [10, 30, 60]
  per_length: 10
  first_start_s: 180
output:
  dir: results/sim_hidden_variable_drive1
