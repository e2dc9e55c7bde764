#!/usr/bin/python3
"""bench/torsional_chain/summarize.py: reads the logs run.sh wrote into one directory and prints
the side-by-side table of netdae and the IDA+KLU reference (markdown), plus a JSON summary
(summary.json in the same directory).

Usage: /usr/bin/python3 summarize.py LOGDIR
"""
import csv
import glob
import json
import os
import re
import statistics
import sys

# w at t = 10 from the reference program at rtol 1e-10, atol 1e-12 (../shared/bench/README.md,
# "Agreement at t = 10"): a second, tighter yardstick for both programs.
TIGHT = {
    10: (30.90106764, 30.89991863, 30.90525333),
    100: (9.970829974, 9.971932483, 9.977016631),
    1000: (3.065426709, 3.066230451, 3.061992477),
    10000: (1.655541461, 0.6921326482, None),
}


def max_rss_mb(err_text):
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", err_text)
    return int(m.group(1)) / 1024.0 if m else float("nan")


def parse_netdae(out_base):
    err = open(out_base + ".err").read()
    r = {"rss_mb": max_rss_mb(err)}
    m = re.search(r"time: build ([\d.e+-]+) s \(load ([\d.e+-]+), sort ([\d.e+-]+), compile ([\d.e+-]+)\), "
                  r"initialize ([\d.e+-]+) s, integrate ([\d.e+-]+) s", err)
    if not m:
        raise RuntimeError("no statistics in %s.err:\n%s" % (out_base, err[-2000:]))
    r["build"], r["load"], r["sort"], r["compile"], r["init"], r["integ"] = map(float, m.groups())
    r["steps"] = int(re.search(r"steps: (\d+)", err).group(1))
    m = re.search(r"unknowns \(IDA\): (\d+) \((\d+) states\)", err)
    r["unknowns"], r["states"] = int(m.group(1)), int(m.group(2))
    r["resevals"] = int(re.search(r"residual evaluations: (\d+)", err).group(1))
    m = re.search(r"Jacobian evaluations: (\d+) \((\d+) colours\)", err)
    r["jacevals"], r["colours"] = int(m.group(1)), int(m.group(2))
    r["newton"] = int(re.search(r"Newton iterations: (\d+)", err).group(1))
    r["errfails"] = int(re.search(r"error test failures: (\d+)", err).group(1))
    with open(out_base.replace(".out", "") + ".csv") as f:
        rows = list(csv.reader(f))
    header = [h.split(" ")[0].split("[")[0].strip() for h in rows[0]]
    last = [float(x) for x in rows[-1]]
    r["t_end"] = last[0]
    r["w"] = last[1:4]  # outputs: w_1, w_{N/2}, w_N (make_chain.py's order)
    r["header"] = header
    return r


def parse_ref(out_base):
    out = open(out_base + ".out").read()
    err = open(out_base + ".err").read()
    line = next(l for l in out.splitlines() if l.startswith("RESULT"))
    kv = dict(tok.split("=", 1) for tok in line.split()[1:])
    return {"rss_mb": max_rss_mb(err), "solve": float(kv["wall_s"]), "setup": float(kv["setup_s"]),
            "steps": int(kv["steps"]), "unknowns": int(kv["n"]), "resevals": int(kv["resevals"]),
            "jacevals": int(kv["jacevals"]), "newton": int(kv["nniters"]), "errfails": int(kv["errtestfails"]),
            "t_end": float(kv["t_end"]), "w": [float(kv["w1"]), float(kv["wmid"]), float(kv["wN"])]}


def agree(a, ref):
    """The README's rule: relative <= 1e-4, or reference below 1e-6 and absolute below 1e-6."""
    d = abs(a - ref)
    if abs(ref) < 1e-6:
        return d, d < 1e-6, "abs"
    return d / abs(ref), d / abs(ref) <= 1e-4, "rel"


def spread(v):
    """(max - min) / median of a list of run times."""
    return (max(v) - min(v)) / statistics.median(v) if len(v) > 1 and statistics.median(v) > 0 else 0.0


def fmt_diff(d, kind):
    return ("%.1e" % d) + ("" if kind == "rel" else " abs")


def main():
    logdir = sys.argv[1]
    ns = sorted({int(re.search(r"netdae_(\d+)_", p).group(1)) for p in glob.glob(os.path.join(logdir, "netdae_*.err"))})
    info = open(os.path.join(logdir, "info.txt")).read() if os.path.exists(os.path.join(logdir, "info.txt")) else ""
    summary = []
    for n in ns:
        nd = [parse_netdae(p[:-4]) for p in sorted(glob.glob(os.path.join(logdir, "netdae_%d_*.err" % n)))]
        rf = [parse_ref(p[:-4]) for p in sorted(glob.glob(os.path.join(logdir, "ref_%d_*.err" % n)))]
        med = lambda rs, k: statistics.median(r[k] for r in rs)
        s = {"N": n, "runs_netdae": len(nd), "runs_ref": len(rf),
             "netdae": {k: med(nd, k) for k in ("build", "load", "sort", "compile", "init", "integ", "rss_mb")},
             "ref": {k: med(rf, k) for k in ("solve", "setup", "rss_mb")}}
        s["netdae"]["integ_all"] = [r["integ"] for r in nd]
        s["ref"]["solve_all"] = [r["solve"] for r in rf]
        for k in ("steps", "unknowns", "states", "resevals", "jacevals", "colours", "newton", "errfails"):
            s["netdae"][k] = nd[0][k]
        for k in ("steps", "unknowns", "resevals", "jacevals", "newton", "errfails"):
            s["ref"][k] = rf[0][k]
        s["ratio"] = s["netdae"]["integ"] / s["ref"]["solve"]
        # Runs r of the two programs ran back to back; the ratio within a pair is less exposed to a
        # slow phase of the shared machine than the ratio of the medians.
        pairs = [a["integ"] / b["solve"] for a, b in zip(nd, rf)]
        s["ratio_pairs"] = pairs
        s["ratio_paired_median"] = statistics.median(pairs)
        s["ratio_init_integ"] = (s["netdae"]["init"] + s["netdae"]["integ"]) / s["ref"]["solve"]
        s["w_netdae"], s["w_ref"] = nd[0]["w"], rf[0]["w"]
        s["t_end"] = (nd[0]["t_end"], rf[0]["t_end"])
        s["agreement"] = [agree(a, b) for a, b in zip(nd[0]["w"], rf[0]["w"])]
        if n in TIGHT:
            s["vs_tight"] = {"netdae": [agree(a, b)[0] if b is not None else None for a, b in zip(nd[0]["w"], TIGHT[n])],
                             "ref": [agree(a, b)[0] if b is not None else None for a, b in zip(rf[0]["w"], TIGHT[n])]}
        s["spread_netdae"], s["spread_ref"] = spread(s["netdae"]["integ_all"]), spread(s["ref"]["solve_all"])
        summary.append(s)

    print(info.strip())
    print()
    print("| N | IDA unknowns netdae / ref | netdae build s (load, sort, compile) | netdae init s | netdae integrate s "
          "| reference solve s | ratio integrate | paired ratios (median; min-max) | ratio init+integrate | steps netdae / ref "
          "| runs, spread netdae / ref |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for s in summary:
        a, b = s["netdae"], s["ref"]
        pr = s["ratio_pairs"]
        print("| %d | %d / %d | %.3g (%.3g, %.3g, %.3g) | %.3g | %.4g | %.4g | **%.2f** | %.2f; %.2f-%.2f | %.2f | %d / %d "
              "| %d, %.0f%% / %d, %.0f%% |" % (
            s["N"], a["unknowns"], b["unknowns"], a["build"], a["load"], a["sort"], a["compile"], a["init"],
            a["integ"], b["solve"], s["ratio"], s["ratio_paired_median"], min(pr), max(pr), s["ratio_init_integ"],
            a["steps"], b["steps"],
            s["runs_netdae"], 100 * s["spread_netdae"], s["runs_ref"], 100 * s["spread_ref"]))
    print()
    print("| N | w_1 netdae / ref | w_N/2 netdae / ref | w_N netdae / ref | diff w_1, w_N/2, w_N (README rule) | "
          "rel. diff to rtol=1e-10 values: w_1, w_N/2 netdae / ref | peak RSS MB netdae / ref |")
    print("|---|---|---|---|---|---|---|")
    for s in summary:
        wn, wr = s["w_netdae"], s["w_ref"]
        ag = ", ".join(fmt_diff(d, k) + ("" if ok else " FAIL") for d, ok, k in s["agreement"])
        allok = all(ok for _, ok, _ in s["agreement"])
        vt = s.get("vs_tight")
        vts = "%.1e, %.1e / %.1e, %.1e" % (vt["netdae"][0], vt["netdae"][1], vt["ref"][0], vt["ref"][1]) if vt else "-"
        print("| %d | %.10g / %.10g | %.10g / %.10g | %.7g / %.7g | %s (%s) | %s | %.0f / %.0f |" % (
            s["N"], wn[0], wr[0], wn[1], wr[1], wn[2], wr[2], ag, "pass" if allok else "FAIL", vts,
            s["netdae"]["rss_mb"], s["ref"]["rss_mb"]))
    print()
    print("| N | netdae: residual evals, Jacobian evals (colours), Newton iters, error-test fails | "
          "reference: residual evals, Jacobian evals, Newton iters, error-test fails | time per step us netdae / ref |")
    print("|---|---|---|---|")
    for s in summary:
        a, b = s["netdae"], s["ref"]
        print("| %d | %d, %d (%d), %d, %d | %d, %d, %d, %d | %.3g / %.3g |" % (
            s["N"], a["resevals"], a["jacevals"], a["colours"], a["newton"], a["errfails"], b["resevals"],
            b["jacevals"], b["newton"], b["errfails"], 1e6 * a["integ"] / a["steps"], 1e6 * b["solve"] / b["steps"]))
    with open(os.path.join(logdir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()
