#!/usr/bin/env python3
"""Per (controller, d0) table of evaluate cases.csv files: collisions (steps, cases), CAV-HDV collisions,
min gap, mean holistic and CAV kJ/km, mean time gap, fallbacks, tube flags, constraint violations (state or input,
any step), certified violations with w in W, preview flags (A3), max CAV speed.

Usage: scripts/collision_table.py CASES.csv ...              one table per file
       scripts/collision_table.py --compact [LABEL=]CASES.csv ...  one table over all files, a row per
           (file, controller, d0) with the safety columns only (LABEL names the file's rows, default its path;
           A.csv+B.csv pools the cases of several files under one label)"""
import csv, sys, collections


def group_stats(rows):
    """(controller, d0) -> the table's numbers, in the files' order."""
    g = collections.OrderedDict()
    for r in rows:
        g.setdefault((r['controller'], r['d0_m']), []).append(r)
    out = collections.OrderedDict()
    for key, rs in g.items():
        f = lambda k: [float(r[k]) for r in rs if k in r and r[k] not in ('', 'nan')]
        mean = lambda xs: sum(xs) / len(xs) if xs else float('nan')
        col = f('collisions')
        out[key] = dict(cases=len(rs), collision_steps=int(sum(col)), collision_cases=sum(1 for x in col if x > 0),
                        collisions_ch=int(sum(f('collisions_ch'))), min_gap=min(f('min_gap_pc_m')),
                        holistic=mean(f('holistic_kj_per_km')), cav=mean(f('cav_kj_per_km')),
                        mean_tg=mean(f('mean_time_gap_s')), fallbacks=int(sum(f('fallbacks'))),
                        tube_flags=int(sum(f('tube_flags'))), violations=int(sum(f('constraint_violations'))),
                        viol_cert_in_W=int(sum(f('violations_certified_in_W'))),
                        preview_flags=int(sum(f('preview_flags'))),
                        max_v=max(f('max_speed_c_mps') or [float('nan')]))
    return out


def full_table(path):
    print(f"## {path}")
    print("| controller | d0 | cases | collision steps (cases) | collisions_ch | min gap m | holistic kJ/km | CAV kJ/km | mean TG s | fallbacks | tube_flags | violations | viol_cert_in_W | preview_flags | max v |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (c, d0), s in group_stats(list(csv.DictReader(open(path)))).items():
        print(f"| {c} | {d0} | {s['cases']} | {s['collision_steps']} ({s['collision_cases']}) | {s['collisions_ch']} | {s['min_gap']:.2f} | "
              f"{s['holistic']:.1f} | {s['cav']:.1f} | {s['mean_tg']:.3f} | {s['fallbacks']} | "
              f"{s['tube_flags']} | {s['violations']} | {s['viol_cert_in_W']} | {s['preview_flags']} | {s['max_v']:.1f} |")
    print()


def compact_table(args):
    print("| run | controller | d0 | cases | collision steps (cases) | collisions_ch | min gap m | fallbacks | tube_flags | violations | viol_cert_in_W |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for arg in args:
        label, paths = arg.split('=', 1) if '=' in arg else (arg, arg)
        rows = [r for path in paths.split('+') for r in csv.DictReader(open(path))]
        for (c, d0), s in group_stats(rows).items():
            print(f"| {label} | {c} | {d0} | {s['cases']} | {s['collision_steps']} ({s['collision_cases']}) | {s['collisions_ch']} | "
                  f"{s['min_gap']:.2f} | {s['fallbacks']} | {s['tube_flags']} | {s['violations']} | {s['viol_cert_in_W']} |")


if __name__ == '__main__':
    if sys.argv[1:2] == ['--compact']:
        compact_table(sys.argv[2:])
    else:
        for path in sys.argv[1:]:
            full_table(path)
