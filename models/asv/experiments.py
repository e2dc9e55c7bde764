#!/usr/bin/python3
"""Run the ASV experiments with netdae, check them against MODELS.md A5, plot them.

    /usr/bin/python3 models/asv/experiments.py --netdae build/netdae --out out/asv [--plots] [--quick]

Runs standing.json, tripod.json, grade.json and the flywheel sweep (flywheel_sweep.json through
`netdae batch`), prints the table of checks and exits 1 if any check fails. --plots writes the PNG
figures next to the results (and --readme-plots into models/asv/ for the README). --quick runs the
walking experiments for 6 cycles instead of 8 (2 discarded as start-up instead of 4) for the test
suite. Needs Debian's python3-numpy (and python3-matplotlib for --plots).
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
F_C = 1.0 / 3.0  # v_M*beta_d/R_l with the imperial values (MODELS.md A3, X1)
STROKE_X = 5.4 * 0.3048 / 5  # R_l/gamma_x
STROKE_Z = 0.30
# Transmission inertias: the Transmission subsystem's defaults in asv_lib.json (node -> J).
J = {"fw": 0.37, "n2": 0.005, "n3": 0.004, "n7": 0.004, "n11": 0.004, "n15": 0.01}
J.update({"n%d" % k: 0.006 for k in (4, 5, 6, 8, 9, 10, 12, 13, 14)})


def load(path):
    with open(path) as f:
        rows = csv.reader(f)
        head = [c.split(" [")[0] for c in next(rows)]
        data = np.array([[float(x) for x in r] for r in rows if r and not r[0].startswith("#")])
    # Rows repeat at event instants (left and right limits); keep the last of each time.
    t = data[:, 0]
    keep = np.append(t[1:] != t[:-1], True)
    return {n: data[keep, i] for i, n in enumerate(head)}


def run(netdae, args, log):
    p = subprocess.run([netdae] + args, capture_output=True, text=True)
    log.append(" ".join(["netdae"] + args) + "\n" + p.stderr)
    if p.returncode != 0:
        sys.stderr.write(p.stderr)
        raise SystemExit("netdae %s failed with status %d" % (" ".join(args), p.returncode))
    return p.stderr


def speed_of(stderr):
    for line in stderr.splitlines():
        if "simulated s per wall s" in line:
            return float(line.split(":")[1].split()[0])
    return float("nan")


def dominant_line(t, y, f_max=5.0):
    """Frequency of the largest spectral line below f_max (Hann window, 16x zero padding)."""
    dt = t[1] - t[0]
    y = y - y.mean()
    n = len(y)
    spec = np.abs(np.fft.rfft(y * np.hanning(n), 16 * n))
    freq = np.fft.rfftfreq(16 * n, dt)
    band = (freq > 0.1) & (freq < f_max)
    return freq[band][np.argmax(spec[band])]


def amplitude_at(t, y, f):
    """Amplitude of the component of y at frequency f (least squares on whole cycles)."""
    c, s = np.cos(2 * np.pi * f * t), np.sin(2 * np.pi * f * t)
    a = np.linalg.lstsq(np.column_stack([c, s, np.ones_like(t)]), y, rcond=None)[0]
    return np.hypot(a[0], a[1])


def line_ratio(d, t_from, i_ef=2.0):
    """Engine torque at the flywheel over the shaft 1-2 (load) torque, both at 2 f_c."""
    t = d["time"]
    m = t >= t_from
    return (i_ef * amplitude_at(t[m], d["pp.engine.tau"][m], 2 * F_C) /
            amplitude_at(t[m], d["tr.shaft12.tau"][m], 2 * F_C))


def standing_checks(d):
    t = d["time"]
    ke = sum(0.5 * J[n] * d["tr.%s.w" % n] ** 2 for n in J)
    loads = 0.0
    names = [("leg%d.%s.pump" % (i, a)) for i in range(1, 7) for a in ("drive", "lift")]
    names += ["tr.lateral%d%s.pump" % (k, s) for k in (12, 13, 14) for s in "ab"]
    pump_power = sum(d[n + ".tau"] * d[n + ".w"] for n in names)
    acc_power = d["tr.accessories.drag.tau"] * d["tr.accessories.drag.w"]
    springs = ["tr.shaft12"] + ["tr.quill%s" % q for q in
                                ("3_4", "4_5", "5_6", "7_8", "8_9", "9_10", "11_12", "12_13", "13_14")]
    spring_power = sum(d[s + ".tau"] * d[s + ".w_rel"] for s in springs)
    belt_power = sum(d["tr.belt%d.F" % b] * d["tr.belt%d.e_dot" % b] for b in (3, 7, 11, 15))
    loads = pump_power + acc_power + spring_power + belt_power
    work = np.trapz(loads, t)
    drop = ke[0] - ke[-1]
    w = d["tr.fw.w"]
    slope = np.polyfit(t[t > 0.5], w[t > 0.5], 1)[0]
    p_seed = -J["fw"] * w * np.gradient(w, t)
    hold = max(np.ptp(d["leg%d.%s.cyl.x" % (i, a)]) for i in range(1, 7) for a in ("drive", "lift"))
    p_lift = d["leg3.lift.cyl.p_A"][-1] - d["leg3.lift.cyl.p_B"][-1]
    return {
        "energy_drop": drop, "load_work": work, "balance": abs(drop - work) / drop,
        "p_seed_mean": p_seed[t > 0.5].mean(), "p_loads_mean": loads[t > 0.5].mean(),
        "decel": slope, "hold": hold, "p_lift": p_lift, "w_end": w[-1],
    }


def walking_checks(d, t_from):
    t = d["time"]
    m = t >= t_from
    out = {}
    for key, name in (("engine", "pp.engine.tau"), ("shaft12", "tr.shaft12.tau")):
        y = d[name][m]
        out[key + "_mean"] = y.mean()
        out[key + "_ripple"] = np.ptp(y)
        out[key + "_line"] = dominant_line(t[m], y)
    worst_x = worst_z = 0.0
    for i in range(1, 7):
        tr = (d["leg%d.gait.support" % i] < 0.5) & m
        worst_x = max(worst_x, np.abs(d["leg%d.drive.cyl.x" % i] - d["leg%d.gait.x_ref" % i])[tr].max())
        worst_z = max(worst_z, np.abs(d["leg%d.lift.cyl.x" % i] - d["leg%d.gait.z_ref" % i])[tr].max())
    out["track_x"] = worst_x / STROKE_X
    out["track_z"] = worst_z / STROKE_Z
    sup4 = (d["leg4.gait.support"] > 0.5) & m
    out["p_lift_middle"] = np.median((d["leg4.lift.cyl.p_A"] - d["leg4.lift.cyl.p_B"])[sup4])
    return out


def plot_walk(d_tripod, t_from, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = d_tripod["time"]
    m = (t >= t_from) & (t <= t_from + 9)
    fig, ax = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    ax[0].plot(t[m], d_tripod["pp.engine.tau"][m], lw=1)
    ax[0].set_ylabel("engine torque [N m]")
    ax[1].plot(t[m], d_tripod["tr.shaft12.tau"][m], lw=0.6)
    ax[1].set_ylabel("shaft 1-2 torque [N m]")
    for name, label in (("leg3.drive", "drive"), ("leg3.lift", "lift")):
        ax[2].plot(t[m], (d_tripod[name + ".cyl.p_A"][m] - d_tripod[name + ".cyl.p_B"][m]) / 1e6, lw=0.8,
                   label="leg 3 %s p_L" % label)
    ax[2].set_ylabel("load pressure [MPa]")
    ax[2].set_xlabel("time [s]")
    ax[2].legend(loc="upper right", fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("ASV tripod gait, level ground, f_c = 1/3 Hz (three gait cycles)")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def plots(d_tripod, sweep, t_from, where):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plot_walk(d_tripod, t_from, os.path.join(where, "tripod.png"))
    fig, ax = plt.subplots(figsize=(6, 4))
    js = [r["J_fw"] for r in sweep]
    ax.loglog(js, [r["engine_ripple"] for r in sweep], "o-", label="simulated engine torque ripple")
    ax.set_xlabel("flywheel inertia J_fw [kg m^2]")
    ax.set_ylabel("engine torque peak-to-peak [N m]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(where, "flywheel_sweep.png"), dpi=80)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--netdae", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--plots", action="store_true")
    ap.add_argument("--readme-plots", action="store_true")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    log = []
    cycles, discard = (6, 2) if a.quick else (8, 4)
    stop = cycles / F_C
    t_from = discard / F_C
    res = {}
    err = run(a.netdae, ["run", os.path.join(HERE, "standing.json"), "-q", "--stats", "-o",
                         os.path.join(a.out, "standing.csv")], log)
    res["standing_speed"] = speed_of(err)
    st = standing_checks(load(os.path.join(a.out, "standing.csv")))
    walks = {}
    for name in ("tripod", "grade"):
        err = run(a.netdae, ["run", os.path.join(HERE, name + ".json"), "-q", "--stats", "--stop", str(stop), "-o",
                             os.path.join(a.out, name + ".csv")], log)
        res[name + "_speed"] = speed_of(err)
        walks[name] = load(os.path.join(a.out, name + ".csv"))
    tri = walking_checks(walks["tripod"], t_from)
    gra = walking_checks(walks["grade"], t_from)
    # The sweep: netdae batch, with the walking length of this run.
    study = json.load(open(os.path.join(HERE, "flywheel_sweep.json")))
    study["model"] = os.path.join(HERE, "tripod.json")
    study["experiment"] = {"stop": stop}
    for mdef in study["metrics"].values():
        mdef["from"], mdef["to"] = t_from, stop
    study_path = os.path.join(a.out, "flywheel_sweep.json")
    json.dump(study, open(study_path, "w"), indent=1)
    shutil.rmtree(os.path.join(a.out, "sweep"), ignore_errors=True)  # a fresh run, not a resume
    run(a.netdae, ["batch", study_path, "-o", os.path.join(a.out, "sweep"), "-j", "2", "-q", "--strict"], log)
    sweep = []
    with open(os.path.join(a.out, "sweep", "summary.csv")) as f:
        for r in csv.DictReader(f):
            row = {k.split(" [")[0]: v for k, v in r.items()}
            case = load(os.path.join(a.out, "sweep", "cases", row["case"] + ".csv"))
            sweep.append({"J_fw": float(row["J_fw"]), "engine_ripple": float(row["engine_ripple"]),
                          "load_ripple": float(row["load_ripple"]),
                          "ratio": line_ratio(case, t_from)})
    sweep.sort(key=lambda r: r["J_fw"])
    ripples = [r["engine_ripple"] for r in sweep]

    checks = [
        ("engine torque line at 2 f_c = %.3f Hz (within 3 %%)" % (2 * F_C), "%.4f Hz" % tri["engine_line"],
         abs(tri["engine_line"] / (2 * F_C) - 1) <= 0.03),
        ("shaft 1-2 torque line at 2 f_c (within 3 %, below 5 Hz)", "%.4f Hz" % tri["shaft12_line"],
         abs(tri["shaft12_line"] / (2 * F_C) - 1) <= 0.03),
        ("engine ripple falls with J_fw (0.185, 0.37, 0.74, 1.48)", ", ".join("%.3g" % r for r in ripples) + " N m",
         all(ripples[k + 1] < ripples[k] for k in range(len(ripples) - 1))),
        ("transfer tracking, drive, within 3 % of stroke", "%.2f %%" % (100 * tri["track_x"]), tri["track_x"] <= 0.03),
        ("transfer tracking, lift, within 3 % of stroke", "%.2f %%" % (100 * tri["track_z"]), tri["track_z"] <= 0.03),
        ("standing: spin-down energy balance within 1 %", "%.4f %% (%.1f J of %.1f J)" %
         (100 * st["balance"], st["load_work"], st["energy_drop"]), st["balance"] <= 0.01),
        ("standing: legs hold position within 1 mm", "%.3f mm" % (1e3 * st["hold"]), st["hold"] <= 1e-3),
        ("60 % grade draws more mean engine torque than level", "%.2f vs %.2f N m" % (gra["engine_mean"],
                                                                                   tri["engine_mean"]),
         gra["engine_mean"] > tri["engine_mean"]),
    ]
    info = [
        ("standing: lift load pressure (MODELS.md 7.8 MPa +- 2 %)", "%.3f MPa" % (st["p_lift"] / 1e6)),
        ("standing: flywheel deceleration (MODELS.md ~ -31 rad/s^2)", "%.1f rad/s^2" % st["decel"]),
        ("standing: seed estimator J_fw*w*alpha vs shaft loads", "%.0f W vs %.0f W" % (st["p_seed_mean"],
                                                                                       st["p_loads_mean"])),
        ("tripod: middle-leg lift pressure in support (MODELS.md ~22.6 MPa)", "%.2f MPa" % (tri["p_lift_middle"] / 1e6)),
        ("tripod: mean engine torque, ripple", "%.2f N m, %.2f N m" % (tri["engine_mean"], tri["engine_ripple"])),
        ("grade: mean engine torque, ripple", "%.2f N m, %.2f N m" % (gra["engine_mean"], gra["engine_ripple"])),
        ("sweep: engine over load torque at 2 f_c (MODELS.md linear estimate 0.79, 0.29, 0.13, 0.06)",
         ", ".join("%.3f" % r["ratio"] for r in sweep)),
        ("simulation speed, simulated s per wall s (standing, tripod, grade)",
         "%.1f, %.1f, %.1f" % (res["standing_speed"], res["tripod_speed"], res["grade_speed"])),
    ]
    print("| check | value | |\n|---|---|---|")
    for name, value, ok in checks:
        print("| %s | %s | %s |" % (name, value, "pass" if ok else "**FAIL**"))
    for name, value in info:
        print("| %s | %s | (reported) |" % (name, value))
    if a.plots or a.readme_plots:
        plots(walks["tripod"], sweep, t_from, HERE if a.readme_plots else a.out)
    with open(os.path.join(a.out, "netdae.log"), "w") as f:
        f.write("\n".join(log))
    if not all(ok for _, _, ok in checks):
        sys.exit(1)


if __name__ == "__main__":
    main()
