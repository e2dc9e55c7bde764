#!/usr/bin/python3
"""Time two (or more) netdae binaries on one netlist, alternating, and report paired ratios.

    /usr/bin/python3 bench/compare_runs.py [--reps 6] [--stop T] NETLIST BASELINE CANDIDATE [MORE...]

Each repetition runs every binary once, in the order given, with `run --stats -q`, and reads the
integration time and the solver counters from the statistics. On a shared or virtual machine the
speed drifts between runs, so the figure to trust is the paired ratio (each binary's time over
the baseline's in the same repetition), reported as median, min and max; medians and minima of
the times are printed too. Exits 1 if a run fails.
"""
import argparse
import re
import statistics
import subprocess
import sys
import tempfile
import os

COUNTERS = {
    "steps": r"steps: (\d+)",
    "jacobians": r"Jacobian evaluations: (\d+)",
    "conv_failures": r"Newton convergence failures: (\d+)",
    "error_test_failures": r"error test failures: (\d+)",
}


def run_once(binary, netlist, stop, out):
    args = [binary, "run", netlist, "--stats", "-q", "-o", out]
    if stop is not None:
        args += ["--stop", str(stop)]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.stderr.write(p.stderr)
        raise SystemExit("%s failed with status %d" % (" ".join(args), p.returncode))
    m = re.search(r"integrate ([0-9.eE+-]+) s", p.stderr)
    if not m:
        raise SystemExit("%s printed no integration time" % binary)
    counters = {k: int(re.search(rx, p.stderr).group(1)) for k, rx in COUNTERS.items() if re.search(rx, p.stderr)}
    return float(m.group(1)), counters


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("netlist")
    ap.add_argument("binaries", nargs="+", help="the baseline first")
    ap.add_argument("--reps", type=int, default=6)
    ap.add_argument("--stop", type=float, default=None, help="stop time, overriding the experiment's")
    a = ap.parse_args()
    if len(a.binaries) < 2:
        ap.error("give a baseline and at least one candidate")
    times = {b: [] for b in a.binaries}
    counters = {}
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "res.csv")
        for _ in range(a.reps):
            for b in a.binaries:
                t, c = run_once(b, a.netlist, a.stop, out)
                times[b].append(t)
                counters[b] = c
    base = a.binaries[0]
    print("%d repetitions of %s%s, alternating" % (a.reps, a.netlist, "" if a.stop is None else " to %g s" % a.stop))
    for b in a.binaries:
        ts = times[b]
        line = "%-40s integrate median %.4f s, min %.4f s" % (b, statistics.median(ts), min(ts))
        line += "; " + ", ".join("%s %d" % kv for kv in counters[b].items())
        if b != base:
            r = [x / y for x, y in zip(ts, times[base])]
            line += "; paired ratio to the baseline: median %.3f (%.3f to %.3f)" % (statistics.median(r), min(r), max(r))
        print(line)


if __name__ == "__main__":
    main()
