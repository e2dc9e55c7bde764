#!/usr/bin/python3
"""bench/torsional_chain/make_chain.py: writes the torsional chain of ../shared/bench/README.md as a
netdae netlist (format 1) for a given N.

Model (node i = 1..N): J_i = 0.01 + 0.001*(i mod 7) kg*m^2; neighbours joined by
rotational.SpringDamper (c = 1e4 N*m/rad, d = 2 N*m*s/rad); engine on node 1,
T_e = 100*(1 - w_1/300) N*m (an Equations component); load on every node,
T_i = -0.01*w_i*|w_i|*(1 + 0.5*sin(2*pi*0.33*t*(1 + i mod 3))).

A node is the reusable subsystem "Node": a rotational.Inertia and its load, an Equations
component. The load modulation 1 + 0.5*sin(2*pi*0.33*t*(1 + m)) takes only three values, so by
default (--modulation shared) three Equations components compute it once each and every node
reads the one it needs through a signal input, as the reference program computes three sines per
residual. --modulation per-node writes the sine inside every node's load instead (N sines per
residual evaluation).

Every node starts at rest (phi = w = 0, fixed start values), so tau = 0 as in the reference.
Experiment: t in [0, 10] s, output every 0.01 s, rtol 1e-6, atol 1e-8. Outputs: w_1, w_{N/2}
(integer division, 1-based, as the reference's "wmid") and w_N only, to compare with the
reference's --store probe mode.

Usage: /usr/bin/python3 make_chain.py N [-o FILE] [--modulation shared|per-node]   (N >= 4)
"""
import argparse
import json
import sys


def node_subsystem(modulation):
    load_eqs = ["w = der(flange.phi)"]
    load = {
        "type": "Equations",
        "description": "speed-dependent load T = -c*w*|w|*s(t); flange.tau is positive into the load",
        "ports": {"flange": "rotational"},
        "variables": {"w": {"unit": "rad/s"}},
        "parameters": {"c": "0.01 N*m*s^2"},
    }
    params = {"J": "0.01 kg*m^2"}
    if modulation == "shared":
        load["ports"]["s"] = "input"
        load_eqs.append("flange.tau = c*w*abs(w)*s")
        ports = {"a": "mass.flange_a", "b": "mass.flange_b", "s": "load.s"}
    else:
        params["m"] = 1  # the node's modulation factor, 1 + (i mod 3)
        load["parameters"]["f"] = "m"
        load_eqs.append("flange.tau = c*w*abs(w)*(1 + 0.5*sin(2*pi*0.33*time*f))")
        ports = {"a": "mass.flange_a", "b": "mass.flange_b"}
    load["equations"] = load_eqs
    return {
        "description": "one inertia of the chain with its speed-dependent load",
        "parameters": params,
        "components": {
            "mass": {"type": "rotational.Inertia", "params": {"J": "J"}, "start": {"phi": 0, "w": 0}},
            "load": load,
        },
        "connections": [["mass.flange_b", "load.flange"]],
        "ports": ports,
    }


def make(n, modulation):
    comps = {
        "engine": {
            "type": "Equations",
            "description": "engine torque T_e = 100*(1 - w/300) into node 1",
            "ports": {"flange": "rotational"},
            "variables": {"w": {"unit": "rad/s"}},
            "parameters": {"T0": "100 N*m", "w0": "300 rad/s"},
            "equations": ["w = der(flange.phi)", "flange.tau = -T0*(1 - w/w0)"],
        }
    }
    conns = [["engine.flange", "n1.a"]]
    if modulation == "shared":
        for m in range(3):
            comps["mod%d" % m] = {
                "type": "Equations",
                "description": "load modulation for nodes with i mod 3 = %d" % m,
                "ports": {"y": "output"},
                "equations": ["y = 1 + 0.5*sin(2*pi*0.33*time*%d)" % (1 + m)],
            }
    mod_sets = [["mod%d.y" % m] for m in range(3)]
    for i in range(1, n + 1):
        J = 0.01 + 0.001 * (i % 7)
        params = {"J": "%.6g kg*m^2" % J}
        if modulation == "per-node":
            params["m"] = 1 + i % 3
        else:
            mod_sets[i % 3].append("n%d.s" % i)
        comps["n%d" % i] = {"type": "Node", "params": params}
        if i < n:
            comps["k%d" % i] = {"type": "rotational.SpringDamper",
                                "params": {"c": "1e4 N*m/rad", "d": "2 N*m*s/rad"}}
            conns.append(["n%d.b" % i, "k%d.flange_a" % i])
            conns.append(["k%d.flange_b" % i, "n%d.a" % (i + 1)])
    if modulation == "shared":
        conns.extend(mod_sets)  # N >= 4: every modulation has readers
    mid = n // 2
    return {
        "netdae": 1,
        "name": "torsional chain N=%d" % n,
        "description": "The torsional-chain benchmark of ../shared/bench/README.md, %d nodes "
                       "(load modulation: %s)." % (n, modulation),
        "subsystems": {"Node": node_subsystem(modulation)},
        "components": comps,
        "connections": conns,
        "experiment": {"start": 0, "stop": 10, "interval": 0.01, "rtol": 1e-6, "atol": 1e-8},
        "outputs": ["n1.mass.w", "n%d.mass.w" % mid, "n%d.mass.w" % n],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("N", type=int)
    ap.add_argument("-o", "--output", help="netlist file (default: standard output)")
    ap.add_argument("--modulation", choices=["shared", "per-node"], default="shared")
    a = ap.parse_args()
    if a.N < 4:
        ap.error("N must be >= 4 (w_1, w_N/2 and w_N are recorded as three distinct outputs)")
    text = json.dumps(make(a.N, a.modulation), indent=1)
    if a.output:
        with open(a.output, "w") as f:
            f.write(text + "\n")
    else:
        sys.stdout.write(text + "\n")


if __name__ == "__main__":
    main()
