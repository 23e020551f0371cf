#!/usr/bin/env python3
"""Per (controller, d0) table of evaluate cases.csv files: collisions (steps, cases), CAV-HDV collisions,
min gap, mean holistic and CAV kJ/km, mean time gap, fallbacks, tube flags, certified violations
with w in W, preview flags (A3), max CAV speed. Usage: scripts/collision_table.py CASES.csv ..."""
import csv, sys, collections
for path in sys.argv[1:]:
    rows = list(csv.DictReader(open(path)))
    g = collections.OrderedDict()
    for r in rows:
        g.setdefault((r['controller'], r['d0_m']), []).append(r)
    print(f"## {path}")
    print("| controller | d0 | cases | collision steps (cases) | collisions_ch | min gap m | holistic kJ/km | CAV kJ/km | mean TG s | fallbacks | tube_flags | viol_cert_in_W | preview_flags | max v |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (c, d0), rs in g.items():
        f = lambda k: [float(r[k]) for r in rs if k in r and r[k] not in ('', 'nan')]
        col = f('collisions'); colc = sum(1 for x in col if x > 0)
        mean = lambda xs: sum(xs) / len(xs) if xs else float('nan')
        print(f"| {c} | {d0} | {len(rs)} | {int(sum(col))} ({colc}) | {int(sum(f('collisions_ch')))} | {min(f('min_gap_pc_m')):.2f} | "
              f"{mean(f('holistic_kj_per_km')):.1f} | {mean(f('cav_kj_per_km')):.1f} | {mean(f('mean_time_gap_s')):.3f} | {int(sum(f('fallbacks')))} | "
              f"{int(sum(f('tube_flags')))} | {int(sum(f('violations_certified_in_W')))} | {int(sum(f('preview_flags')))} | {max(f('max_speed_c_mps') or [float('nan')]):.1f} |")
    print()
