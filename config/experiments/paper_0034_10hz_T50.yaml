# The paper preset at T = 50 (see paper_0034_10hz.yaml, whose T = 10 run this repeats at five times the sequence length).
# Its preset: mini-batches of 800, SGD with learning rate 0.05 and Torch's decay 5e-3; simple RNN with T = 10, 20, 50
# and LSTM with T = 10), the nine navigation error states. Slow: see docs/dkf.md (run with scripts/experiments.sh --with-paper).
data:
  format: kitti_oxts
  path: data/kitti/raw_sync/2011_10_03_drive_0034_oxts
  gnss_sigma_m: [0.05, 0.05, 0.1]
imu: {arw_deg_sqrt_h: 3.0, vrw_mps_sqrt_h: 3.0, gyro_bias_deg_h: 2.0, acc_bias_mgal: 50}
filter: {gnss_velocity: false, drop_interpolated_imu: true, innovation_gate_chi2: 0}  # gate off: the figures of docs/dkf.md and docs/motion.md were measured without it
deep:
  preset: paper
  split: {train_fraction: 0.6, validation_fraction: 0.15, outage_lengths_s: [10, 20, 30, 60], outages_per_length: 10}
  variants:
    - {name: paper_rnn_T50, cell: rnn, sequence_length: 50, outputs: nav9, epochs: 10}
output:
  dir: results/paper_0034_10hz_T50
