"""Runs tests/serve/sweep.json into a fresh folder: the sweep that the serve and browser
tests open. Usage: make_sweep.py FREEWAY SWEEP.json OUT_DIR"""

import os
import shutil
import subprocess
import sys

freeway, sweep, out = sys.argv[1:4]
sweep = os.path.abspath(sweep)  # the records' origins name the scenario files absolutely
shutil.rmtree(out, ignore_errors=True)
p = subprocess.run([freeway, "sweep", sweep, "--out", out, "--jobs", "2"], capture_output=True, text=True)
sys.stderr.write(p.stderr[-2000:])
sys.exit(p.returncode if p.returncode != 1 else 0)  # 1: some runs failed, as the demo's do
