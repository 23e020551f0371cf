#!/usr/bin/python3
"""Figures and report.md from `ecodrive evaluate` directories and `ecodrive train` run dirs.

    /usr/bin/python3 scripts/make_report.py --eval results/eval_paper \
        [--scenarios results/eval_scenarios] [--runs runs/paper_rmpc_rl_s1 runs/paper_rl_s1 ...] \
        [--seeds results/eval_paper_s1 results/eval_paper_s2 ...] --out results/report

Figures (PNG, in OUT/figures): tube trajectory in (x1, x2) with the constraint lines, the
tightened set and the nominal plan; PV/CAV/HDV speeds per controller; RL action vs
certified action; intervention |u_s - u_L| per evaluation; training reward curves (mean and spread over seeds); validation curves
(train.validation) with the chosen policy; holistic energy
distributions per controller; HDV energy distributions for scenarios A/B/C; calibrated T
distribution; T-hat over time against the true T. OUT/report.md embeds them next to the
evaluation's summary table(s). Every figure whose inputs are missing is skipped with a note.
Needs matplotlib and numpy only (the system python, /usr/bin/python3).
"""

import argparse
import csv
import glob
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import yaml
except ImportError:  # config.yaml is only used for labels
    yaml = None

COLORS = {"idm": "tab:gray", "idm_c": "tab:orange", "rmpc": "tab:blue", "rmpc_rl": "tab:green",
          "rl": "tab:red", "rmpc_rl_B": "tab:olive", "rmpc_rl_C": "tab:green"}
SPARE_COLORS = ["tab:purple", "tab:brown", "tab:pink", "tab:cyan"]  # none of the above



def finite_or_inf(j):
    """tube_sets.json writes unbounded set limits as the strings "inf" / "-inf" (JSON has no
    infinity): turn them back into floats."""
    if isinstance(j, dict):
        return {k: finite_or_inf(v) for k, v in j.items()}
    if isinstance(j, list):
        return [finite_or_inf(v) for v in j]
    if j in ("inf", "-inf"):
        return float(j)
    return j

def color(label, i=0):
    return COLORS.get(label, SPARE_COLORS[i % len(SPARE_COLORS)])


def read_csv(path):
    """Rows as dicts; numeric fields converted to float where possible."""
    with open(path, newline="") as f:
        lines = [l for l in f if not l.startswith("#")]
    rows = []
    for r in csv.DictReader(lines):
        out = {}
        for k, v in r.items():
            try:
                out[k] = float(v)
            except (TypeError, ValueError):
                out[k] = v
        rows.append(out)
    return rows


def col(rows, key):
    return np.array([r[key] for r in rows], dtype=float)


def load_yaml(path):
    if yaml is None or not os.path.exists(path):
        return {}
    with open(path) as f:
        return yaml.safe_load(f) or {}


class EvalDir:
    """One `ecodrive evaluate` output directory."""

    def __init__(self, path):
        self.path = path
        self.cases = read_csv(os.path.join(path, "cases.csv"))
        self.config = load_yaml(os.path.join(path, "config.yaml"))
        self.controllers = []
        for r in self.cases:
            if r["controller"] not in self.controllers:
                self.controllers.append(r["controller"])
        self.d0s = sorted({r["d0_m"] for r in self.cases})
        self.sets = None
        p = os.path.join(path, "tube_sets.json")
        if os.path.exists(p):
            with open(p) as f:
                self.sets = finite_or_inf(json.load(f))
        self.trajectories = {}  # (case_name, controller, d0 or None) -> rows
        for p in sorted(glob.glob(os.path.join(path, "trajectories", "*.csv"))):
            parts = os.path.basename(p)[:-4].split("__")
            d0 = float(parts[2][3:]) if len(parts) > 2 and parts[2].startswith("d0_") else None
            self.trajectories[(parts[0], parts[1], d0)] = read_csv(p)
        self.scenario = {r["controller"]: r["scenario"] for r in self.cases}

    def safe_d0(self):
        """The largest d0 run (the safe formulation when both were run)."""
        return self.d0s[-1]

    def rows(self, controller, d0=None):
        d0 = self.safe_d0() if d0 is None else d0
        return [r for r in self.cases if r["controller"] == controller and r["d0_m"] == d0]

    def trajectory(self, controller, d0=None):
        """The trajectory of `controller` (first recorded case), at d0 (safe d0 by default)."""
        want = self.safe_d0() if d0 is None else d0
        for (case, ctrl, tr_d0), rows in self.trajectories.items():
            if ctrl == controller and (tr_d0 is None or tr_d0 == want):
                return case, rows
        return None, None


def savefig(fig, out_dir, name, made):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    made.append(name)
    return path


def fig_tube(ev, out_dir, made, notes):
    ctrls = [c for c in ev.controllers if ev.scenario.get(c) != "A"]
    ctrls = [c for c in ctrls if ev.trajectory(c)[1] and np.isfinite(col(ev.trajectory(c)[1], "x_nom1")).any()]
    if not ctrls or ev.sets is None:
        notes.append("tube trajectory: no B/C trajectory with a nominal plan or no tube_sets.json")
        return
    s = ev.sets
    fig, axes = plt.subplots(1, len(ctrls), figsize=(5.2 * len(ctrls), 4.4), squeeze=False)
    Z = np.array(s["Z"]["vertices"])
    for ax, c in zip(axes[0], ctrls):
        case, tr = ev.trajectory(c)
        x1, x2 = col(tr, "x1"), col(tr, "x2")
        n1, n2 = col(tr, "x_nom1"), col(tr, "x_nom2")
        ok = np.isfinite(n1) & np.isfinite(n2)
        for k in np.nonzero(ok)[0][:: max(1, ok.sum() // 12)]:
            poly = Z + np.array([n1[k], n2[k]])
            ax.fill(poly[:, 0], poly[:, 1], color="tab:orange", alpha=0.12, lw=0)
        ax.plot(n1[ok], n2[ok], "--", color="tab:orange", lw=1.2, label=r"nominal $\bar x^*(0|k)$")
        ax.plot(x1, x2, "-", color=color(c), lw=1.2, label="actual x(k)")
        ax.plot(x1[:1], x2[:1], "o", color="k", ms=4, label="k = 0")
        X, Xb = s["X"], s["X_bar"]
        ax.axvline(X["x1_min"], color="k", lw=1.2, label="X bounds")
        for v in (X["x2_min"], X["x2_max"]):
            if np.isfinite(v):  # the safe formulation has no x2_max
                ax.axhline(v, color="k", lw=1.2)
        ax.axvline(Xb["x1_min"], color="k", ls=":", lw=1, label=r"$\bar X$ = X ⊖ Z")
        for v in (Xb["x2_min"], Xb["x2_max"]):
            if np.isfinite(v):
                ax.axhline(v, color="k", ls=":", lw=1)
        lo = min(X["x1_min"] - 1, np.nanmin(x1) - 1)
        hi = max(np.nanmax(x1) + 1, 5)
        ax.set_xlim(lo, hi)
        x2_top = X["x2_max"] if np.isfinite(X["x2_max"]) else -np.inf
        ax.set_ylim(min(X["x2_min"], np.nanmin(x2)) - 0.8, max(x2_top, np.nanmax(x2)) + 0.8)
        ax.set_xlabel(r"$x_1 = s_{pc} - h v_c - d_0$ (m)")
        ax.set_ylabel(r"$x_2 = v_p - v_c$ (m/s)")
        ax.set_title("%s, %s (T = %.2f s)" % (c, case, tr[0]["T_true"]))
        ax.legend(fontsize=7, loc="lower right")
    savefig(fig, out_dir, "tube_trajectory.png", made)


def fig_velocity(ev, out_dir, made, notes):
    ctrls = [c for c in ev.controllers if ev.trajectory(c)[1]]
    if not ctrls:
        notes.append("velocity profiles: no trajectories")
        return
    fig, axes = plt.subplots(len(ctrls), 1, figsize=(8, 2.3 * len(ctrls)), sharex=True, squeeze=False)
    for ax, c in zip(axes[:, 0], ctrls):
        case, tr = ev.trajectory(c)
        t = col(tr, "t_s")
        ax.plot(t, col(tr, "v_p"), color="k", lw=1.2, label="PV")
        if ev.scenario.get(c) != "A":
            ax.plot(t, col(tr, "v_c"), color=color(c), lw=1.2, label="CAV")
        ax.plot(t, col(tr, "v_h"), color="tab:purple", lw=1.0, ls="--", label="HDV")
        ax.set_ylabel("speed (m/s)")
        ax.set_title("%s (%s, T = %.2f s)" % (c, case, tr[0]["T_true"]), fontsize=9)
        ax.legend(fontsize=7, ncol=3, loc="lower right")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    savefig(fig, out_dir, "velocity_profiles.png", made)


def fig_actions(ev, out_dir, made, notes):
    ctrls = []
    for c in ev.controllers:
        tr = ev.trajectory(c)[1]
        if tr and np.isfinite(col(tr, "u_rl")).any():
            ctrls.append(c)
    if not ctrls:
        notes.append("RL vs certified action: no trajectory with an RL action (needs rmpc_rl / rl policies)")
        return
    fig, axes = plt.subplots(len(ctrls), 1, figsize=(8, 2.6 * len(ctrls)), sharex=True, squeeze=False)
    for ax, c in zip(axes[:, 0], ctrls):
        case, tr = ev.trajectory(c)
        t = col(tr, "t_s")
        applied = "applied, certified $u_s$" if "rmpc" in c else "applied (no certification)"
        ax.plot(t, col(tr, "u_c"), color=color(c), lw=1.2, label=applied)
        ax.plot(t, col(tr, "u_rl"), color="tab:red", ls="--", lw=1.0, label=r"RL action $u_L$")
        ax.set_ylabel(r"accel. (m/s$^2$)")
        ax.set_title("%s (%s)" % (c, case), fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    savefig(fig, out_dir, "rl_vs_certified_action.png", made)


def fig_intervention(evs, out_dir, made, notes):
    """|u_s - u_L| per (evaluation, controller with an RL action): mean over all steps, the
    cases' p95 averaged over cases, share of steps above 0.1 m/s^2 (summary.md's definition)."""
    bars = []  # (label, mean, p95, frac)
    for ev in evs:
        if not ev.cases or "p95_abs_rl_correction" not in ev.cases[0]:
            continue
        name = os.path.basename(os.path.normpath(ev.path))
        for c in ev.controllers:
            rows = [r for r in ev.rows(c) if np.isfinite(r["mean_abs_rl_correction"])]
            if not rows:
                continue
            w = col(rows, "steps")
            bars.append(("%s\n%s" % (name, c), float(np.sum(col(rows, "mean_abs_rl_correction") * w) / np.sum(w)),
                         float(np.mean(col(rows, "p95_abs_rl_correction"))),
                         float(np.sum(col(rows, "frac_rl_correction_above_0.1") * w) / np.sum(w)), c))
    if not bars:
        notes.append("intervention: no evaluation with an RL action and the p95 / share columns")
        return
    fig, axes = plt.subplots(1, 3, figsize=(max(9, 1.2 * len(bars) * 3), 3.4))
    x = np.arange(len(bars))
    for ax, k, title in zip(axes, (1, 2, 3), (r"mean $|u_s-u_L|$ (m/s$^2$)", r"p95 $|u_s-u_L|$ (m/s$^2$)",
                                               r"share of steps above 0.1 m/s$^2$")):
        ax.bar(x, [b[k] for b in bars], color=[color(b[4]) for b in bars])
        ax.set_xticks(x)
        ax.set_xticklabels([b[0] for b in bars], fontsize=6, rotation=60, ha="right")
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3, axis="y")
    savefig(fig, out_dir, "intervention.png", made)


def smooth(y, w):
    if w <= 1 or len(y) < w:
        return y
    k = np.ones(w) / w
    return np.convolve(y, k, mode="valid")


def fig_training(runs, out_dir, made, notes):
    groups = {}
    for run in runs:
        path = os.path.join(run, "metrics.csv")
        if not os.path.exists(path):
            notes.append("training curves: %s has no metrics.csv" % run)
            continue
        label, _ = run_label(run)
        rows = read_csv(path)
        if rows:
            groups.setdefault(label, []).append(col(rows, "return"))
    if not groups:
        notes.append("training curves: no run directories given")
        return
    fig, ax = plt.subplots(figsize=(7.5, 4))
    late = []  # the curves after the first 10 % of training set the y range (collision penalties
    # of the unfiltered baseline's first episodes would flatten everything else)
    for i, (label, curves) in enumerate(sorted(groups.items())):
        n = min(len(c) for c in curves)
        w = max(1, n // 50)
        Y = np.array([smooth(c[:n], w) for c in curves])
        x = np.arange(Y.shape[1]) + w
        m = Y.mean(axis=0)
        c = color(color_key(label), i)
        ax.plot(x, m, color=c, label="%s (%d seed%s)" % (label, len(curves), "s" * (len(curves) > 1)))
        if len(curves) > 1:
            ax.fill_between(x, Y.min(axis=0), Y.max(axis=0), color=c, alpha=0.2)
        late.append(Y[:, Y.shape[1] // 10:])
    lo = min(float(np.min(y)) for y in late if y.size)
    hi = max(float(np.max(y)) for y in late if y.size)
    if hi > lo:
        ax.set_ylim(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo))
    ax.set_xlabel("episode")
    ax.set_ylabel("episode return (moving mean)")
    ax.set_title("Training reward (band: min–max over seeds)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    savefig(fig, out_dir, "training_rewards.png", made)


def color_key(label):
    """The COLORS key of a run label: "rmpc_rl (B)" -> "rmpc_rl_B"."""
    return label.replace(" (", "_").rstrip(")")


def run_label(run):
    cfg = load_yaml(os.path.join(run, "config.yaml"))
    algo = (cfg.get("train") or {}).get("algorithm") or re.sub(r"_s\d+$", "", os.path.basename(run.rstrip("/")))
    scen = (cfg.get("world") or {}).get("scenario", "")
    return "%s%s" % (algo, "" if scen in ("", "C") else " (%s)" % scen), cfg


def fig_validation(runs, out_dir, made, notes):
    """Validation holistic consumption over training per run (train.validation), the chosen
    best policy marked."""
    logs = [(run, read_csv(os.path.join(run, "validation.csv"))) for run in runs
            if os.path.exists(os.path.join(run, "validation.csv"))]
    logs = [(run, rows) for run, rows in logs if rows]
    if not logs:
        notes.append("validation curves: no run has a validation.csv")
        return
    fig, ax = plt.subplots(figsize=(7.5, 4))
    styles = ["-", "--", ":", "-."]
    seen = {}
    for run, rows in logs:
        label, cfg = run_label(run)
        k = seen.setdefault(label, [0])
        ep, hol = col(rows, "episode"), col(rows, "mean_holistic_kj_per_km")
        c = color(color_key(label), 0)
        ax.plot(ep, hol, styles[k[0] % len(styles)], color=c, lw=1,
                label="%s seed %s" % (label, cfg.get("seed", "?")))
        best = [r for r in rows if r["best"] == 1.0]
        if best:
            b = best[-1]
            ax.plot([b["episode"]], [b["mean_holistic_kj_per_km"]], "o", color=c, ms=6)
        k[0] += 1
    first_cfg = run_label(logs[0][0])[1]
    start = ((first_cfg.get("train") or {}).get("validation") or {}).get("start_episode")
    if start:
        ax.axvline(start, color="k", lw=0.8, alpha=0.5)
    lo = np.nanpercentile(np.concatenate([col(r, "mean_holistic_kj_per_km") for _, r in logs]), 2)
    ax.set_ylim(lo - 10, lo + 120)
    ax.set_xlabel("episode")
    ax.set_ylabel("validation mean holistic kJ/km")
    ax.set_title("Validation of the deterministic policy (dot: best_policy.pt; line: start_episode)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    savefig(fig, out_dir, "validation_curves.png", made)


def seed_table(evs):
    """Mean holistic kJ/km per paper-protocol evaluation directory (one per seed) and the
    margins the issue asks for, with the mean over the seeds."""
    if len(evs) < 1:
        return []
    ctrls = [c for c in evs[0].controllers if c not in ("idm", "idm_c")]
    if "rmpc" not in ctrls:
        return []
    lines = ["## Paper protocol over seeds (mean holistic kJ/km)", "",
             "One evaluation directory per training seed; `rmpc` does not learn, so it is the same in "
             "every directory. \"below RMPC\" = (RMPC − x) / RMPC; \"vs RL\" = (x − RL) / RL with x "
             "the certified policy.", ""]
    learned = [c for c in ctrls if c != "rmpc"]
    header = "| seed dir | d0 (m) | " + " | ".join(ctrls) + " | " + " | ".join(
        "%s below RMPC" % c for c in learned) + " | rmpc_rl vs rl |"
    lines += [header, "|" + "---|" * (2 + len(ctrls) + len(learned) + 1)]
    for d0 in evs[0].d0s:
        means = []
        for ev in evs:
            m = {c: float(np.mean(col(ev.rows(c, d0), "holistic_kj_per_km"))) for c in ctrls if ev.rows(c, d0)}
            means.append(m)
            lines.append(row_text(os.path.basename(ev.path.rstrip("/")), d0, ctrls, learned, m))
        if len(evs) > 1:
            avg = {c: float(np.mean([m[c] for m in means if c in m])) for c in ctrls}
            lines.append(row_text("**mean of %d seeds**" % len(evs), d0, ctrls, learned, avg))
    return lines + [""]


def row_text(name, d0, ctrls, learned, m):
    cells = ["%.2f" % m[c] if c in m else "–" for c in ctrls]
    below = ["%.2f %%" % (100 * (m["rmpc"] - m[c]) / m["rmpc"]) if c in m else "–" for c in learned]
    vs = "%+.2f %%" % (100 * (m["rmpc_rl"] - m["rl"]) / m["rl"]) if "rmpc_rl" in m and "rl" in m else "–"
    return "| %s | %g | %s | %s | %s |" % (name, d0, " | ".join(cells), " | ".join(below), vs)


def fig_energy(ev, out_dir, made, notes):
    """Holistic consumption per CAV controller (scenario A has no CAV: its holistic figure is
    the HDV's alone, so it is left out). Controllers far off the others' scale (median more
    than twice the lowest) are listed in the legend but not drawn, to keep the rest readable."""
    ctrls = [c for c in ev.controllers if ev.scenario.get(c) != "A"]
    if not ctrls:
        notes.append("holistic energy distribution: no CAV controller")
        return
    fig, axes = plt.subplots(1, len(ev.d0s), figsize=(6.5 * len(ev.d0s), 4), squeeze=False)
    for ax, d0 in zip(axes[0], ev.d0s):
        data = {c: col(ev.rows(c, d0), "holistic_kj_per_km") for c in ctrls}
        med = {c: np.nanmedian(v) for c, v in data.items()}
        base = min(med.values())
        shown = [c for c in ctrls if med[c] <= 2 * base]
        lo = min(np.nanpercentile(data[c], 0.5) for c in shown)
        hi = max(np.nanpercentile(data[c], 99.5) for c in shown)
        bins = np.linspace(lo, hi, 35) if hi > lo else 10
        for i, c in enumerate(ctrls):
            d = data[c]
            if c in shown:
                ax.hist(d, bins=bins, alpha=0.55, color=color(c, i), label="%s (mean %.1f)" % (c, np.nanmean(d)))
            else:
                ax.plot([], [], " ", label="%s: off scale (mean %.0f)" % (c, np.nanmean(d)))
        ax.set_xlabel("holistic consumption CAV + HDV (kJ/km)")
        ax.set_ylabel("cases")
        ax.set_title("d0 = %.1f m, %d cases" % (d0, len(data[ctrls[0]])))
        ax.legend(fontsize=8)
    savefig(fig, out_dir, "holistic_energy_distribution.png", made)


def fig_hdv_scenarios(evs, out_dir, made, notes):
    series = []  # (label, values)
    for ev in evs:
        for c in ev.controllers:
            sc = ev.scenario.get(c, "?")
            label = "%s: %s" % (sc, c)
            if any(l == label for l, _ in series):
                continue
            series.append((label, col(ev.rows(c), "hdv_kj_per_km")))
    scen = {l.split(":")[0] for l, _ in series}
    if len(scen) < 2:
        notes.append("HDV energy per scenario: fewer than two scenarios evaluated")
        return
    series.sort()
    fig, ax = plt.subplots(figsize=(7.5, 4))
    ax.boxplot([v for _, v in series], labels=[l for l, _ in series], showmeans=True)
    ax.set_ylabel("HDV consumption (kJ/km)")
    ax.set_title("HDV energy per scenario (A: no CAV; B: CAV-only objective; C: holistic)")
    ax.grid(alpha=0.3, axis="y")
    plt.setp(ax.get_xticklabels(), rotation=15, fontsize=8)
    savefig(fig, out_dir, "hdv_energy_scenarios.png", made)


def fig_T_distribution(ev, out_dir, made, notes):
    path = os.path.join(ev.path, "calibration.csv")
    if not os.path.exists(path):
        notes.append("T distribution: no calibration.csv (protocol without calibration)")
        return
    rows = read_csv(path)
    T = col(rows, "time_headway")
    lo, hi = 0.5, 3.0
    ec = ev.config.get("eval") or {}
    lo, hi = ec.get("time_headway_min", lo), ec.get("time_headway_max", hi)
    inside = (T >= lo) & (T <= hi)
    fig, ax = plt.subplots(figsize=(7, 3.8))
    bins = np.linspace(0, max(5.0, T.max()), 51)
    ax.hist(T[inside], bins=bins, color="tab:blue", alpha=0.8, label="in [%.1f, %.1f] s: %d" % (lo, hi, inside.sum()))
    ax.hist(T[~inside], bins=bins, color="tab:gray", alpha=0.6, label="outside: %d" % (~inside).sum())
    ax.set_xlabel("calibrated IDM time headway T (s)")
    ax.set_ylabel("drivers")
    ax.set_title("Driver preferences from %d NGSIM I-80 events" % len(T))
    ax.legend(fontsize=8)
    savefig(fig, out_dir, "T_distribution.png", made)


def fig_T_hat(ev, out_dir, made, notes):
    ctrls = [c for c in ev.controllers if ev.scenario.get(c) != "A" and ev.trajectory(c)[1]]
    if not ctrls:
        notes.append("T-hat: no B/C trajectories")
        return
    fig, ax = plt.subplots(figsize=(7.5, 3.6))
    T = None
    for i, c in enumerate(ctrls):
        case, tr = ev.trajectory(c)
        ax.plot(col(tr, "t_s"), col(tr, "T_hat"), color=color(c, i), lw=1.2, label=r"$\hat T$ behind %s" % c)
        T = tr[0]["T_true"]
    ax.axhline(T, color="k", ls="--", lw=1, label="true T = %.2f s" % T)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("time headway (s)")
    ax.set_title("Online estimate of the HDV's time headway")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    savefig(fig, out_dir, "T_hat.png", made)


def training_table(runs):
    """Markdown rows per training run: episodes, collisions (the RL baseline's count of
    paper §V-B), constraint violations, fallbacks, final mean return and holistic kJ/km, and
    the best validated policy (train.validation)."""
    lines = []
    for run in runs:
        path = os.path.join(run, "metrics.csv")
        if not os.path.exists(path):
            continue
        rows = read_csv(path)
        if not rows:
            continue
        cfg = load_yaml(os.path.join(run, "config.yaml"))
        algo = (cfg.get("train") or {}).get("algorithm", "?")
        scen = (cfg.get("world") or {}).get("scenario", "?")
        tail = rows[-max(1, len(rows) // 10):]
        best = "–"
        vpath = os.path.join(run, "validation.csv")
        if os.path.exists(vpath):
            vrows = read_csv(vpath)
            chosen = [r for r in vrows if r["best"] == 1.0]
            if chosen and vrows:
                b, last = chosen[-1], vrows[-1]
                best = "episode %d: %.1f (final %.1f)" % (b["episode"], b["mean_holistic_kj_per_km"],
                                                          last["mean_holistic_kj_per_km"])
        lines.append("| %s | %s | %s | %s | %d | %d | %d | %d | %.2f | %.1f | %s |" % (
            os.path.basename(run.rstrip("/")), algo, scen, cfg.get("seed", "?"), len(rows),
            int(col(rows, "collisions").sum()), int(col(rows, "constraint_violations").sum()),
            int(col(rows, "fallbacks").sum()), np.mean(col(tail, "return")),
            np.nanmean(col(tail, "holistic_kj_per_km")), best))
    if not lines:
        return []
    return ["## Training runs", "",
            "| run | algorithm | scenario | seed | episodes | collisions | constraint violations | fallbacks | "
            "mean return (last 10 %) | holistic kJ/km (last 10 %) | best validated policy, validation kJ/km |",
            "|---|---|---|---|---|---|---|---|---|---|---|"] + lines + [""]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--eval", nargs="+", required=True, help="evaluate output directories (first: main one)")
    ap.add_argument("--scenarios", nargs="*", default=[], help="evaluation directories of scenarios A/B/C")
    ap.add_argument("--runs", nargs="*", default=[], help="training run directories (metrics.csv)")
    ap.add_argument("--seeds", nargs="*", default=[],
                    help="paper-protocol evaluation directories, one per training seed (seed table)")
    ap.add_argument("--out", required=True, help="report directory")
    a = ap.parse_args()

    fig_dir = os.path.join(a.out, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    evs = [EvalDir(p) for p in a.eval]
    scen = [EvalDir(p) for p in a.scenarios]
    main_ev = evs[0]
    made, notes = [], []
    fig_tube(main_ev, fig_dir, made, notes)
    fig_velocity(main_ev, fig_dir, made, notes)
    fig_actions(main_ev, fig_dir, made, notes)
    fig_intervention(evs + scen, fig_dir, made, notes)
    fig_training(a.runs, fig_dir, made, notes)
    fig_validation(a.runs, fig_dir, made, notes)
    fig_energy(main_ev, fig_dir, made, notes)
    fig_hdv_scenarios(scen + [main_ev], fig_dir, made, notes)
    fig_T_distribution(main_ev, fig_dir, made, notes)
    fig_T_hat(scen[0] if scen else main_ev, fig_dir, made, notes)

    captions = {
        "tube_trajectory.png": "Tube trajectory in (x1, x2): actual state, nominal plan x̄*(0|k) with the tube "
        "x̄ ⊕ Z (shaded), constraint lines of X (solid) and X̄ (dotted).",
        "velocity_profiles.png": "PV / CAV / HDV speeds per controller (named case).",
        "rl_vs_certified_action.png": "RL action u_L against the applied, certified action u_s.",
        "intervention.png": "How far the applied input is from the RL action: mean and p95 |u_s − u_L| and the "
        "share of steps above 0.1 m/s², per evaluation and controller.",
        "training_rewards.png": "Training reward curves, mean and spread over seeds.",
        "validation_curves.png": "Validation (100 training drivers, fixed disturbances) of the deterministic "
        "policy during training; the dot is the policy kept as best_policy.pt.",
        "holistic_energy_distribution.png": "Holistic (CAV + HDV) consumption over the cases, per controller.",
        "hdv_energy_scenarios.png": "HDV consumption in scenarios A / B / C.",
        "T_distribution.png": "Calibrated driver time headways T.",
        "T_hat.png": "Online estimate T̂ over time against the true T.",
    }
    lines = ["# ecodrive report", ""]
    lines += seed_table([EvalDir(p) for p in a.seeds])
    for ev in evs + scen:
        p = os.path.join(ev.path, "summary.md")
        if os.path.exists(p):
            with open(p) as f:
                text = f.read()
            lines += [re.sub(r"^(#+) ", r"#\1 ", text, flags=re.M), ""]  # one level below the report's title
    lines += training_table(a.runs)
    lines += ["## Figures", ""]
    for name in made:
        lines += ["### %s" % captions.get(name, name), "", "![%s](figures/%s)" % (name, name), ""]
    if notes:
        lines += ["## Figures not made", ""] + ["- %s" % n for n in notes] + [""]
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(lines))
    print("report: %s/report.md, %d figures%s" % (a.out, len(made), (", skipped: " + "; ".join(notes)) if notes else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
