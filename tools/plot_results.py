#!/usr/bin/python3
"""Figures of a dkf results folder: `dkf plot RESULTS_DIR` (the script is src/cli/plot_results.py).

  /usr/bin/python3 tools/plot_results.py RESULTS_DIR [--out DIR]

Kept so that the older command line and the scripts calling it work; it runs the script `dkf plot`
runs, with the same arguments.
"""
import os
import runpy
import sys

script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src", "cli", "plot_results.py")
sys.argv[0] = script
runpy.run_path(script, run_name="__main__")
