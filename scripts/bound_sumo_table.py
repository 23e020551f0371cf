#!/usr/bin/env python3
"""Table of the SUMO CAV-only bound (issue 24): per variant (main flow x penetration), the mean
over cosim seeds of the recorded idm CAVs and the bound behind the same recorded leaders.

    scripts/bound_sumo_table.py ROOT

ROOT/q{FLOW}_p{PEN}_s{SEED}/idm/cases.csv (ecodrive cosim, controllers [idm], record_leaders)
and ROOT/.../bound/cases.csv (ecodrive bound --recorded). Per seed, over the segments the bound
solved: energy / distance summed over segments (kJ/km), the same kinetic-neutral (E - K(v_end) +
K(v_start), from each segment's kinetic-neutral kJ/km and distance), the mean over segments of
each one's mean time gap; and the idm CAVs' whole-run kJ/km (sum of cav_energy_J / distance_m),
throughput and mean speed. The table gives the mean of the per-seed figures.
"""
import csv
import collections
import os
import re
import sys


def per_seed(d):
    b = list(csv.DictReader(open(os.path.join(d, "bound", "cases.csv"))))
    solved = [r for r in b if r["status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level")]
    f = lambda rows, c: sum(float(r[c]) for r in rows)
    out = {"segments": len(b), "solved": len(solved), "band": float(b[0]["time_gap_max_s"])}
    for who in ("recorded", "bound"):
        e, dist = f(solved, who + "_energy_J"), f(solved, who + "_distance_m")
        kn = sum(float(r[who + "_cav_kj_per_km_kinetic_neutral"]) * float(r[who + "_distance_m"]) for r in solved)
        out[who] = e / dist
        out[who + "_kn"] = kn / dist
        out[who + "_tg"] = f(solved, who + "_mean_time_gap_s") / len(solved)
    out["bound_outside"] = sum(int(r["bound_steps_outside_bound_set"]) for r in solved)
    out["bound_band_excess"] = max(float(r["bound_max_band_excess_m"]) for r in solved)
    out["gap_error"] = max(float(r["recorded_max_gap_error_m"]) for r in b)
    cases = list(csv.DictReader(open(os.path.join(d, "idm", "cases.csv"))))
    out["idm_run"] = f(cases, "cav_energy_J") / f(cases, "distance_m")
    out["throughput"] = float(cases[0]["traffic_throughput_veh_h"])
    out["speed"] = float(cases[0]["traffic_mean_speed_m_s"])
    return out


def main():
    root = sys.argv[1]
    variants = collections.defaultdict(dict)
    for name in sorted(os.listdir(root)):
        m = re.fullmatch(r"q(\d+)_p([\d.]+)_s(\d+)", name)
        if m and os.path.exists(os.path.join(root, name, "bound", "cases.csv")):
            variants[(int(m[1]), float(m[2]))][int(m[3])] = per_seed(os.path.join(root, name))
    w = sys.stdout.write
    w("| main flow veh/h | CAV share | seeds | segments solved / recorded (per seed) | band TG s | "
      "idm CAV kJ/km (segments) | bound kJ/km | bound saving | idm / bound kinetic-neutral kJ/km | "
      "idm / bound mean TG s | idm CAVs' whole run kJ/km | throughput veh/h | mean speed m/s |\n")
    w("|" + "---|" * 13 + "\n")
    for (q, p), seeds in sorted(variants.items()):
        m = lambda k: sum(s[k] for s in seeds.values()) / len(seeds)
        solved = " ".join(f"{s['solved']}/{s['segments']}" for _, s in sorted(seeds.items()))
        saving = 100 * (1 - m("bound") / m("recorded"))
        w(f"| {q} | {p:g} | {','.join(map(str, sorted(seeds)))} | {solved} | {m('band'):.2f} | {m('recorded'):.1f} | "
          f"{m('bound'):.1f} | {saving:.1f} % | {m('recorded_kn'):.1f} / {m('bound_kn'):.1f} | "
          f"{m('recorded_tg'):.2f} / {m('bound_tg'):.2f} | {m('idm_run'):.1f} | {m('throughput'):.0f} | {m('speed'):.2f} |\n")
    checks = [s for v in variants.values() for s in v.values()]
    w(f"\nChecks over all {len(checks)} runs: bound steps outside its set {sum(s['bound_outside'] for s in checks)}, "
      f"largest band excess {max(s['bound_band_excess'] for s in checks):.2e} m, largest replayed-gap error of the "
      f"recorded CAVs {max(s['gap_error'] for s in checks):.2e} m.\n")


if __name__ == "__main__":
    main()
