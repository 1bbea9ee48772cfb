#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the embedded data: the EKF on KITTI
# 2011_10_03_drive_0034 (10 Hz) with GNSS outages, then the deep EKF against the EKF on the same drive
# (fast preset: trained on the first 60 % of the drive, tested on the rest, in true GNSS outages), with plots.
# Builds only what it runs, the CLI (not the tests and benchmarks: scripts/test.sh builds those), and
# the Python module (docs/python.md) at the end, after the results are out.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" "$root/build" dkf
cd "$root"
./build/dkf ekf --config config/kitti_0034_10hz.yaml
./build/dkf plot results/kitti_0034_10hz
./build/dkf experiment --quiet --config config/experiments/demo_dkf_0034_10hz.yaml
/usr/bin/python3 tools/plot_experiment.py results/demo_dkf_0034_10hz
# The module target exists only where pybind11 and python3-dev were found (CMakeLists.txt).
# (The list is read whole first: grep -q would close the pipe early, and pipefail would fail the test.)
targets="$(cmake --build build --target help)"
if [[ "$targets" == *dkf_python* ]]; then
  cmake --build build -j"$(nproc)" --target dkf_python
  echo "Python module: PYTHONPATH=build/python /usr/bin/python3 -c 'import dkf' (docs/python.md)"
fi
