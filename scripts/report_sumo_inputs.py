"""Reading the SUMO matrix (scripts/traffic_sumo_matrix.sh's OUT) and the SUMO CAV-only bound
(results/bound_sumo) for the report scripts (scripts/report_energy_throughput.py,
scripts/report_bound_shares.py). The per-run readers are those of scripts/traffic_sumo_table.py and
scripts/bound_sumo_table.py; this module finds the runs, checks them and averages over cosim seeds.
Every problem is a ReportInputError naming the directory or file and what was expected."""
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bound_sumo_table  # noqa: E402  (the bound's per-run reader)
import traffic_sumo_table  # noqa: E402  (the matrix's per-run reader)

RUN_NAME = re.compile(r"q(\d+)_p([\d.]+)_s(\d+)")
MEASURES = ("cav", "follower", "fleet", "throughput", "speed")


class ReportInputError(Exception):
    pass


def _runs(root, required):
    """{(flow, penetration): {seed: run dir}} of ROOT's q<flow>_p<pen>_s<seed> dirs holding every
    file of `required` (paths relative to the run dir)."""
    if not os.path.isdir(root):
        raise ReportInputError(f"{root}: not a directory")
    found = {}
    for name in sorted(os.listdir(root)):
        m = RUN_NAME.fullmatch(name)
        if not m:
            continue
        d = os.path.join(root, name)
        missing = [f for f in required if not os.path.isfile(os.path.join(d, f))]
        if missing:
            raise ReportInputError(f"{d}: missing {', '.join(missing)}")
        found.setdefault((int(m[1]), float(m[2])), {})[int(m[3])] = d
    if not found:
        raise ReportInputError(f"{root}: no run directories q<flow>_p<share>_s<seed>/ with {', '.join(required)}")
    return found


def _read(reader, path):
    try:
        return reader(path)
    except (KeyError, ValueError, IndexError, ZeroDivisionError) as e:
        raise ReportInputError(f"{path}: unreadable run ({type(e).__name__}: {e})") from e


def load_matrix(root):
    """{(flow, pen): {"seeds": [..], "labels": [..], "factory": {label: factory},
    "mean": {label: {measure: mean over seeds}}, "per_seed": {seed: {label: cell}}}}.
    Every seed of a variant must have the same controllers."""
    out = {}
    for variant, seeds in _runs(root, ("traffic.csv", "cases.csv")).items():
        per_seed = {s: _read(traffic_sumo_table.cell, d) for s, d in seeds.items()}
        for s, cell in per_seed.items():
            if not cell:
                raise ReportInputError(f"{seeds[s]}/traffic.csv: no controller rows")
        labels = list(next(iter(per_seed.values())).keys())
        for s, cell in per_seed.items():
            if sorted(cell) != sorted(labels):
                raise ReportInputError(f"{seeds[s]}: controllers {sorted(cell)}, other seeds of the variant have {sorted(labels)}")
        mean = {l: {k: traffic_sumo_table.mean([per_seed[s][l][k] for s in per_seed]) for k in MEASURES} for l in labels}
        factory = {l: next(iter(per_seed.values()))[l]["factory"] for l in labels}
        out[variant] = {"seeds": sorted(per_seed), "labels": labels, "factory": factory, "mean": mean, "per_seed": per_seed}
    return out


def load_bound(root):
    """{(flow, pen): {"seeds": [..], "recorded": idm CAVs' kJ/km over the solved segments, "bound": the
    bound's, "saving": 1 - bound/recorded, "solved", "segments", "throughput", "speed" (the idm run's)}},
    each the mean over seeds of the per-seed figures (as scripts/bound_sumo_table.py)."""
    out = {}
    for variant, seeds in _runs(root, (os.path.join("bound", "cases.csv"), os.path.join("idm", "cases.csv"))).items():
        per_seed = {s: _read(bound_sumo_table.per_seed, d) for s, d in seeds.items()}
        for s, r in per_seed.items():
            if r["solved"] == 0:
                raise ReportInputError(f"{seeds[s]}/bound/cases.csv: no solved segment")
        m = lambda k: sum(r[k] for r in per_seed.values()) / len(per_seed)
        out[variant] = {"seeds": sorted(per_seed), "recorded": m("recorded"), "bound": m("bound"),
                        "saving": 1.0 - m("bound") / m("recorded"), "throughput": m("throughput"), "speed": m("speed"),
                        "solved": sum(r["solved"] for r in per_seed.values()),
                        "segments": sum(r["segments"] for r in per_seed.values())}
    return out


def require_label(matrix, label):
    for variant, v in matrix.items():
        if label not in v["labels"]:
            raise ReportInputError(f"variant q{variant[0]} p{variant[1]:g}: no controller `{label}` (has {', '.join(v['labels'])})")


def finite(x):
    return isinstance(x, float) and math.isfinite(x)
