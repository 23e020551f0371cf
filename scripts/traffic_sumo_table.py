#!/usr/bin/python3
"""The SUMO highway matrix of issue 24 as markdown, from scripts/traffic_sumo_matrix.sh's OUT.
    /usr/bin/python3 scripts/traffic_sumo_table.py OUT [BASELINE_LABEL]
Per variant (main flow x CAV penetration) and controller, means over the cosim seeds (and, for
the certified RL policies, over the policies too, the row `rmpc_rl (mean)`): the CAVs' and
their followers' kJ/km (mean over completed trips, as summary.md), the fleet's kJ/km (every
vehicle, traffic.csv), throughput and mean speed (every vehicle), collisions (all vehicles),
and the differences to the baseline (default `idm`, the human-driven CAV slot). `follower/fleet
<= base on every seed` checks each seed's value for the policy mean against the baseline's."""
import csv
import math
import os
import re
import sys
from collections import defaultdict


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def mean(xs):
    xs = [x for x in xs if math.isfinite(x)]
    return sum(xs) / len(xs) if xs else math.nan


def cell(dirpath):
    """{label: dict(measure -> value), factory}."""
    out = {}
    traffic = {r["run"]: r for r in rows(os.path.join(dirpath, "traffic.csv"))}
    cases = defaultdict(list)
    for r in rows(os.path.join(dirpath, "cases.csv")):
        cases[r["run"]].append(r)
    for label, t in traffic.items():
        done = [r for r in cases[label] if r["completed"] == "1"]
        out[label] = {
            "factory": t["controller"],
            "cav": mean([float(r["cav_kj_per_km"]) for r in done]),
            "follower": mean([float(r["follower_kj_per_km"]) for r in done]),
            "fleet": float(t.get("fleet_kj_per_km", "nan")),
            "throughput": float(t["throughput_veh_h"]),
            "speed": float(t["mean_speed_m_s"]),
            "collisions": int(t["collisions"]),
            "cav_collisions": sum(int(r["collisions"]) for r in cases[label]),
        }
    return out


def pct(x, base):
    return 100.0 * (x - base) / base


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    root = sys.argv[1]
    base_label = sys.argv[2] if len(sys.argv) > 2 else "idm"
    cells = defaultdict(dict)  # (flow, pen) -> seed -> cell
    for name in sorted(os.listdir(root)):
        m = re.fullmatch(r"q(\d+)_p([\d.]+)_s(\d+)", name)
        if m and os.path.isfile(os.path.join(root, name, "traffic.csv")):
            cells[(int(m[1]), float(m[2]))][int(m[3])] = cell(os.path.join(root, name))
    measures = ["cav", "follower", "fleet", "throughput", "speed"]
    print("| main flow veh/h | CAV share | controller | seeds | CAV kJ/km | vs base % | follower kJ/km | vs base % | "
          "fleet kJ/km | vs base % | throughput veh/h | vs base % | mean speed m/s | vs base % | collisions | "
          "follower, fleet <= base on every seed |")
    print("|" + "---|" * 16)
    for (flow, pen), seeds in sorted(cells.items()):
        labels = list(next(iter(seeds.values())).keys())
        base = {k: mean([seeds[s][base_label][k] for s in seeds]) for k in measures}
        groups = [(label, [label]) for label in labels]
        rl = [l for l in labels if seeds[next(iter(seeds))][l]["factory"] == "rmpc_rl"]
        if len(rl) > 1:
            groups.append(("rmpc_rl (mean)", rl))
        for name, members in groups:
            per_seed = {s: {k: mean([seeds[s][l][k] for l in members]) for k in measures} for s in seeds}
            v = {k: mean([per_seed[s][k] for s in seeds]) for k in measures}
            coll = sum(seeds[s][l]["collisions"] for s in seeds for l in members)
            check = ""
            if name != base_label:
                ok = all(per_seed[s]["follower"] <= seeds[s][base_label]["follower"] and
                         per_seed[s]["fleet"] <= seeds[s][base_label]["fleet"] for s in seeds)
                check = "yes" if ok else "no"
            cols = [str(flow), f"{pen:g}", name, str(len(seeds))]
            for k, digits in (("cav", 1), ("follower", 1), ("fleet", 1), ("throughput", 0), ("speed", 2)):
                cols.append(f"{v[k]:.{digits}f}")
                cols.append("–" if name == base_label else f"{pct(v[k], base[k]):+.2f}")
            cols += [str(coll), check]
            print("| " + " | ".join(cols) + " |")


if __name__ == "__main__":
    main()
