#!/usr/bin/python3
"""Plot a tripod or grade result file: plot_run.py RESULT.csv OUT.png (used by `make run`)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import experiments  # noqa: E402

if __name__ == "__main__":
    d = experiments.load(sys.argv[1])
    experiments.plot_walk(d, 4 / experiments.F_C, sys.argv[2])
