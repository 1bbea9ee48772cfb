#!/usr/bin/env bash
# Re-runs every experiment whose numbers the README and docs/dkf.md quote, on the embedded data, and
# writes their report folders under results/ (each with summary.md and PNG figures).
# The paper preset (3000 hidden units) is slow: pass --with-paper to include it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" "$root/build" >/dev/null
cd "$root"
dkf=./build/dkf
for c in kitti_0034_10hz kitti_0034_100hz kitti_0034_10hz_position_only kitti_0034_100hz_position_only \
         kitti_0034_10hz_nhc kitti_0034_100hz_nhc mems_0708 mems_0708_nhc; do
  $dkf ekf -c config/$c.yaml >/dev/null
  echo "ekf $c: results/$c/summary.md"
done
$dkf simulate --config config/sim/hidden_variable_drive1.yaml --out results/sim/hidden_variable_drive1 >/dev/null
# Experiment 3, across drives: the fast model trained on all of drive 2011_10_03_drive_0027 (its last 15 % for
# validation), then run on the unseen drive 0034 against the EKF with the same settings.
mkdir -p results/cross
$dkf train -q -c config/experiments/dkf_0034_10hz.yaml -d data/kitti/raw_sync/2011_10_03_drive_0027_oxts \
  -m results/cross/fast_trained_on_0027.dkfm >/dev/null
$dkf run -c config/kitti_0034_10hz_position_only.yaml -m results/cross/fast_trained_on_0027.dkfm \
  -o results/cross/deep_on_0034 >/dev/null
D=data/kitti/raw_sync
$dkf train -q -c config/experiments/dkf_0034_10hz.yaml -d $D/2011_10_03_drive_0027_oxts -d $D/2011_09_30_drive_0018_oxts \
  -d $D/2011_10_03_drive_0042_oxts -d $D/2011_09_30_drive_0020_oxts -d $D/2011_09_30_drive_0027_oxts \
  -d $D/2011_09_30_drive_0034_oxts -d $D/2011_10_03_drive_0047_oxts -m results/cross/fast_trained_on_7_drives.dkfm >/dev/null
$dkf run -c config/kitti_0034_10hz_position_only.yaml -m results/cross/fast_trained_on_7_drives.dkfm \
  -o results/cross/deep7_on_0034 >/dev/null
echo "experiment 3: results/cross/deep_on_0034/ and deep7_on_0034/ against results/kitti_0034_10hz_position_only/"

experiments="dkf_0027_10hz_validation dkf_0034_10hz dkf_0034_10hz_em dkf_0034_100hz dkf_0034_10hz_nhc dkf_sim_hidden_variable
             dkf_mems_0708 dkf_mems_0708_nhc"
[[ "${1:-}" == "--with-paper" ]] && experiments="$experiments paper_0034_10hz paper_0034_10hz_T20 paper_0034_10hz_T50"
for e in $experiments; do
  $dkf experiment -q -c config/experiments/$e.yaml >/dev/null
  /usr/bin/python3 tools/plot_experiment.py results/$e >/dev/null
  echo "experiment $e: results/$e/summary.md"
done
