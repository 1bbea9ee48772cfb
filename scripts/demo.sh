#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the embedded data: the EKF on KITTI
# 2011_10_03_drive_0034 (10 Hz) with simulated GNSS outages and the outage study; then the plots.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" "$root/build"
cd "$root"
./build/dkf ekf --config config/kitti_0034_10hz.yaml
/usr/bin/python3 tools/plot_results.py results/kitti_0034_10hz
