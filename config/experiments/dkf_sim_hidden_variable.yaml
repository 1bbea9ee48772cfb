# Experiment 4: the deep EKF against the EKF on a simulated drive with a temperature-driven (hidden-variable)
# IMU error the EKF's Gauss-Markov model cannot describe; the truth is exact. Make the data first:
#   build/dkf simulate --config config/sim/hidden_variable_drive1.yaml --out results/sim/hidden_variable_drive1
# The filter knows the simulator's white-noise and Gauss-Markov parameters exactly. GNSS at 1 Hz, so the
# modelling step runs at 1 Hz: T = 10 is 10 s of history.
data:
  format: dkf_csv
  path: results/sim/hidden_variable_drive1
imu: {arw_deg_sqrt_h: 0.15, vrw_mps_sqrt_h: 0.03, gyro_bias_deg_h: 3.0, acc_bias_mgal: 147.1, gyro_bias_tau_s: 1000, acc_bias_tau_s: 1000}
filter:
  innovation_gate_chi2: 0            # gate off: the figures of docs/dkf.md and docs/motion.md were measured without it
  lever_arm_m: [0.8, -0.3, -1.2]
  max_imu_gap_s: 0.25
deep:
  preset: fast
  split: {train_fraction: 0.6, validation_fraction: 0.15, outage_lengths_s: [10, 30, 60], outages_per_length: 10}
  variants:
    - {name: fast}
    - {name: imu_inputs, inputs: errors+imu}
    - {name: nll_sigma, loss: gaussian_nll}
    - {name: nav9, outputs: nav9}
output:
  dir: results/dkf_sim_hidden_variable
