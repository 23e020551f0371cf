"""ecodrive.Certifier against the `ecodrive certify` CLI, row for row, its input checks and
one Certifier shared by threads."""

import csv
import os
import subprocess
import sys

import numpy as np
import pytest

import ecodrive
from conftest import QUICK_CONFIG, read_csv, run_cli


def random_rows(rng, n, horizon):
    """States across X (and some outside), RL actions across U, some pure-RMPC rows."""
    x = np.column_stack([rng.uniform(-2.5, 12.0, n), rng.uniform(-5.5, 5.5, n)])
    u = rng.uniform(-3.5, 3.5, n)
    pure = rng.random(n) < 0.25
    ap = rng.uniform(-2.0, 2.0, (n, horizon))
    return x, u, pure, ap


def speeds(n, seed=8):
    """CAV speeds v_c (m/s) for n rows: standing CAVs (the brake backup brakes at 0), slow ones
    (the stop row binds) and cruising ones."""
    rng = np.random.default_rng(seed)
    p = rng.random(n)
    return np.where(p < 0.2, 0.0, np.where(p < 0.4, rng.uniform(0.0, 3.0, n), rng.uniform(3.0, 30.0, n)))


def write_states(path, x, u, pure, ap, v_c):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x1", "x2", "u_rl", "v_c"] + [f"ap_{i}" for i in range(ap.shape[1])])
        for i in range(len(x)):
            w.writerow([repr(x[i, 0]), repr(x[i, 1]), "" if pure[i] else repr(u[i]), repr(v_c[i])] +
                       [repr(a) for a in ap[i]])


def cli_number(cell):
    return float(cell) if cell != "" else np.nan


@pytest.mark.parametrize("overrides", [[], ["mpc.horizon=20"]])
def test_certifier_equals_the_cli(ecodrive_bin, tmp_path, overrides):
    config = ecodrive.load_config(QUICK_CONFIG, overrides=overrides)
    certifier = ecodrive.Certifier(config)
    rng = np.random.default_rng(3)
    x, u, pure, ap = random_rows(rng, 120, certifier.horizon - 3)  # fewer predictions than N: rest are 0
    v_c = speeds(len(x))
    states = tmp_path / "states.csv"
    write_states(states, x, u, pure, ap, v_c)
    args = ["certify", QUICK_CONFIG, "--in", states, "--out", tmp_path / "out.csv"]
    for o in overrides:
        args += ["--set", o]
    run_cli(ecodrive_bin, *args)
    rows = read_csv(tmp_path / "out.csv")
    assert len(rows) == len(x)

    u_safe, status, info = certifier.certify(x, u, ap, pure_rmpc=pure, v_c=v_c)
    assert list(status) == [r["status"] for r in rows]
    assert list(info["qp"]) == [r["qp"] for r in rows]
    assert set(status) >= {"certified", "backup_brake"}  # the sample covers both (infeasible rows: brake backup)
    cli = {k: np.array([cli_number(r[k]) for r in rows]) for k in ("u_safe", "u_rl", "ubar0", "cost", "xbar0_1", "xbar0_2")}
    np.testing.assert_allclose(u_safe, cli["u_safe"], rtol=1e-10, atol=1e-11)  # the CLI writes 12 digits
    np.testing.assert_allclose(info["u_rl"], cli["u_rl"], rtol=1e-10, atol=1e-11)
    np.testing.assert_allclose(info["ubar0"], cli["ubar0"], rtol=1e-10, atol=1e-11)
    np.testing.assert_allclose(info["cost"], cli["cost"], rtol=1e-10, atol=1e-11)
    np.testing.assert_allclose(info["xbar0"][:, 0], cli["xbar0_1"], rtol=1e-10, atol=1e-11)
    np.testing.assert_allclose(info["xbar0"][:, 1], cli["xbar0_2"], rtol=1e-10, atol=1e-11)
    assert list(info["iterations"]) == [int(r["iterations"]) for r in rows]
    assert list(info["fast_path"].astype(int)) == [int(r["fast_path"]) for r in rows]
    assert np.all(np.isnan(info["u_rl"][pure]))
    U = (config["mpc.u_min"], config["mpc.u_max"])
    assert np.all((u_safe >= U[0]) & (u_safe <= U[1]))


def test_certifier_with_v_c_equals_the_cli(ecodrive_bin, tmp_path):
    """The optional CAV speed: the same rows with a v_c column (some cells empty) through the CLI."""
    config = ecodrive.load_config(QUICK_CONFIG)
    certifier = ecodrive.Certifier(config)
    rng = np.random.default_rng(5)
    n = 150
    x, u, pure, ap = random_rows(rng, n, certifier.horizon)
    ap[: n // 5, 0] = rng.uniform(-7.0, -4.6, n // 5)  # leaders braking beyond mpc.leader_decel_max
    v_c = rng.uniform(0.0, 3.0, n)                      # slow CAVs: the stop row and standstill preview bind
    unknown = rng.random(n) < 0.2
    states = tmp_path / "states.csv"
    with open(states, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x1", "x2", "u_rl", "v_c"] + [f"ap_{i}" for i in range(ap.shape[1])])
        for i in range(n):
            w.writerow([repr(x[i, 0]), repr(x[i, 1]), "" if pure[i] else repr(u[i]),
                        "" if unknown[i] else repr(v_c[i])] + [repr(a) for a in ap[i]])
    run_cli(ecodrive_bin, "certify", QUICK_CONFIG, "--in", states, "--out", tmp_path / "out.csv")
    rows = read_csv(tmp_path / "out.csv")
    assert len(rows) == n

    u_safe, status, info = certifier.certify(x, u, ap, pure_rmpc=pure, v_c=np.ma.masked_array(v_c, mask=unknown))
    assert list(status) == [r["status"] for r in rows]
    assert list(info["qp"]) == [r["qp"] for r in rows]
    np.testing.assert_allclose(u_safe, [float(r["u_safe"]) for r in rows], rtol=1e-10, atol=1e-11)
    np.testing.assert_allclose(info["v_c"], [cli_number(r["v_c"]) for r in rows], rtol=1e-10)  # 12 digits
    assert list(info["leader_outside_bounds"].astype(int)) == [int(r["leader_outside_bounds"]) for r in rows]
    assert list(info["backup_guaranteed"].astype(int)) == [int(r["backup_guaranteed"]) for r in rows]
    assert info["leader_outside_bounds"].any() and info["backup_guaranteed"].any()
    # v_c is not ignored: with every speed unknown some rows certify differently (the stop row,
    # the guarantee).
    u_without, _, info_without = certifier.certify(x, u, ap, pure_rmpc=pure,
                                                   v_c=np.ma.masked_array(v_c, mask=np.ones(n, bool)))
    assert not info_without["backup_guaranteed"].any()
    assert np.any(np.abs(u_without - u_safe) > 1e-9)
    with pytest.raises(ValueError, match="v_c: expected shape"):
        certifier.certify(x, u, ap, v_c=v_c[:-1])
    with pytest.raises(ValueError, match="v_c: row 0 is not finite"):
        certifier.certify(x, u, ap, v_c=np.full(n, np.nan))


def test_rows_are_independent_and_pure_rmpc_spellings_agree():
    certifier = ecodrive.Certifier(QUICK_CONFIG)
    x, u, pure, ap = random_rows(np.random.default_rng(5), 40, 6)
    v = speeds(len(x))
    u_s, status, _ = certifier.certify(x, u, ap, pure_rmpc=pure, v_c=v)
    again, _, _ = certifier.certify(x, u, ap, pure_rmpc=pure, v_c=v)  # no state carried over
    np.testing.assert_array_equal(u_s, again)
    order = np.random.default_rng(1).permutation(len(x))
    permuted, permuted_status, _ = certifier.certify(x[order], u[order], ap[order], pure_rmpc=pure[order],
                                                     v_c=v[order])
    np.testing.assert_array_equal(permuted, u_s[order])
    np.testing.assert_array_equal(permuted_status, status[order])
    masked, _, _ = certifier.certify(x, np.ma.masked_array(u, mask=pure), ap, v_c=v)
    np.testing.assert_array_equal(masked, u_s)
    all_pure, _, _ = certifier.certify(x, None, ap, v_c=v)
    np.testing.assert_array_equal(all_pure, certifier.certify(x, u, ap, pure_rmpc=np.ones(len(x), bool), v_c=v)[0])
    one, one_status, _ = certifier.certify(x[0], u[0], ap[0], pure_rmpc=pure[:1], v_c=v[0])
    assert one[0] == u_s[0] and one_status[0] == status[0]


def test_stateful_certifier_keeps_each_rows_plan():
    # The paper's backup, which applies a shifted plan wherever it is (the default formulation
    # uses it only inside the plan's tube, and brakes from a state that is not brake-savable).
    paper_backup = ["mpc.backup=linear_feedback", "mpc.brake_savable=false"]
    certifier = ecodrive.Certifier(ecodrive.load_config(QUICK_CONFIG, overrides=paper_backup), num_envs=2)
    x = np.array([[1.0, 0.5], [2.0, -0.5]])
    v = np.array([10.0, 10.0])
    certifier.certify(x, np.array([0.5, -0.5]), v_c=v)
    # A state outside the tube region: the QP is infeasible; row 0 falls back on its plan,
    # row 1 (no plan) on the paper's K x ("infeasible": never certified).
    far = np.array([[-30.0, 0.0], [-30.0, 0.0]])
    certifier.reset(1)
    _, status, info = certifier.certify(far, np.zeros(2), v_c=v)
    assert status[0] == "fallback_shifted_plan" and info["plan_age"][0] == 1
    assert status[1] == "infeasible"
    # The default formulation: the same far state is not brake-savable, so both rows brake.
    default = ecodrive.Certifier(QUICK_CONFIG, num_envs=2)
    default.certify(x, np.array([0.5, -0.5]), v_c=v)
    _, status, _ = default.certify(far, np.zeros(2), v_c=v)
    assert list(status) == ["backup_brake", "backup_brake"]
    with pytest.raises(ValueError, match="2 envs"):
        certifier.certify(np.zeros((3, 2)), np.zeros(3), v_c=np.zeros(3))


def test_bad_inputs_raise_clear_errors():
    certifier = ecodrive.Certifier(QUICK_CONFIG)
    N = certifier.horizon
    with pytest.raises(ValueError, match=r"x: expected shape \(B, 2\)"):
        certifier.certify(np.zeros((4, 3)), np.zeros(4))
    with pytest.raises(ValueError, match=r"u_rl: expected shape \(4,\)"):
        certifier.certify(np.zeros((4, 2)), np.zeros(3))
    with pytest.raises(ValueError, match="more than the horizon"):
        certifier.certify(np.zeros((4, 2)), np.zeros(4), np.zeros((4, N + 1)))
    with pytest.raises(ValueError, match="pure_rmpc"):
        certifier.certify(np.zeros((4, 2)), np.zeros(4), pure_rmpc=np.zeros(4))
    x = np.zeros((4, 2))
    x[2, 1] = np.nan
    v = np.full(4, 10.0)
    with pytest.raises(ValueError, match="x: row 2 is not finite"):
        certifier.certify(x, np.zeros(4), v_c=v)
    with pytest.raises(ValueError, match="u_rl: row 1 is not finite"):
        certifier.certify(np.zeros((4, 2)), np.array([0.0, np.inf, 0.0, 0.0]), v_c=v)
    with pytest.raises(ValueError, match="x: expected numbers"):
        certifier.certify([["a", "b"]], [0.0], v_c=[10.0])
    # A NaN action on a pure-RMPC row is not used, so it is fine.
    certifier.certify(np.zeros((2, 2)), np.array([np.nan, 0.0]), pure_rmpc=np.array([True, False]), v_c=v[:2])


PAPER_FORMULATION = ["mpc.x2_max_hard=true", "mpc.terminal_set=nominal", "mpc.stop_aware=false",
                     "mpc.preview_memory=false", "mpc.backup=linear_feedback", "mpc.brake_savable=false",
                     "mpc.respect_speed_limit=false"]


@pytest.mark.parametrize("overrides,needs", [
    ([], True),  # the default (safe) formulation: stop row, brake backup
    (PAPER_FORMULATION, False),
    (PAPER_FORMULATION + ["mpc.stop_aware=true"], True),
    (PAPER_FORMULATION + ["mpc.backup=brake"], True),
    (PAPER_FORMULATION + ["mpc.backup=brake", "mpc.brake_savable=true"], True),
])
def test_a_call_without_v_c_is_refused_where_the_formulation_uses_it(overrides, needs):
    certifier = ecodrive.Certifier(ecodrive.load_config(QUICK_CONFIG, overrides=overrides))
    assert certifier.needs_v_c == needs
    x, u, pure, ap = random_rows(np.random.default_rng(2), 60, certifier.horizon)
    v = speeds(len(x))
    with_speed, _, _ = certifier.certify(x, u, ap, v_c=v)
    unknown, _, _ = certifier.certify(x, u, ap, v_c=np.ma.masked_array(v, mask=np.ones(len(x), bool)))
    if needs:
        with pytest.raises(ValueError, match="v_c: this config's formulation needs the CAV speed"):
            certifier.certify(x, u, ap)
        assert np.any(unknown != with_speed)  # and the speed changes some rows' u_s
    else:
        # Nothing in this formulation reads v_c: None, unknown and known speeds agree bitwise.
        without, _, _ = certifier.certify(x, u, ap)
        np.testing.assert_array_equal(without, with_speed)
        np.testing.assert_array_equal(unknown, with_speed)


def test_invalid_rows_as_status():
    config = ecodrive.load_config(QUICK_CONFIG)
    certifier = ecodrive.Certifier(config)
    u_s, status, _ = certifier.certify(np.array([[1.0, 0.0], [1.0, 0.0]]), np.array([np.nan, 0.5]),
                                       on_invalid="status", v_c=np.array([10.0, 10.0]))
    assert status[0] == "invalid_input" and status[1] == "certified"
    assert config["mpc.u_min"] <= u_s[0] <= config["mpc.u_max"]


def test_closed_loop_certifier_checks_the_worlds_noise_against_w():
    """Certifier(num_envs=E) certifies the config's world, so its noise must fit W (as for VecEnv)."""
    config = ecodrive.load_config(QUICK_CONFIG, overrides=["world.disturbance.measurement_bound_s=100"])
    ecodrive.Certifier(config)  # independent rows, as `ecodrive certify`: no world involved
    with pytest.raises(ecodrive.ConfigError, match="world.disturbance.measurement_bound_s"):
        ecodrive.Certifier(config, num_envs=4)
    stress = ecodrive.load_config(QUICK_CONFIG, overrides=["world.disturbance.measurement_bound_s=100",
                                                           "world.disturbance.beyond_mpc_bound=true"])
    assert ecodrive.Certifier(stress, num_envs=4).num_envs == 4


TWO_THREADS = """
import sys, threading
import numpy as np
import ecodrive

config = ecodrive.load_config(sys.argv[1], overrides=sys.argv[3:])
shared = ecodrive.Certifier(config, num_envs=None if sys.argv[2] == "rows" else 4)
N = shared.horizon
rng = np.random.default_rng(4)
B = [3, 5] if sys.argv[2] == "rows" else [4, 4]  # independent rows: different batch sizes
inputs = [(np.column_stack([rng.uniform(-1, 10, b), rng.uniform(-3, 3, b)]), rng.uniform(-3, 3, b),
           rng.uniform(-1, 1, (b, N)), rng.uniform(0, 25, b)) for b in B]
results, errors = [[], []], []

def work(t):
    x, u, ap, v_c = inputs[t]
    try:
        for _ in range(300):
            results[t].append(shared.certify(x, u, ap, v_c=v_c)[0])
    except Exception as e:  # noqa: BLE001 -- reported to the test
        errors.append(repr(e))

threads = [threading.Thread(target=work, args=(t,)) for t in range(2)]
for t in threads:
    t.start()
for t in threads:
    t.join()
assert not errors, errors
if sys.argv[2] == "rows":
    # Rows are independent: every call equals one call of a Certifier of its own.
    for t in range(2):
        own = ecodrive.Certifier(config).certify(*inputs[t][:3], v_c=inputs[t][3])[0]
        assert all(np.array_equal(r, own) for r in results[t]), t
print("ok", len(results[0]) + len(results[1]))
"""


@pytest.mark.parametrize("mode", ["rows", "envs"])
def test_one_certifier_shared_by_two_threads(mode):
    """Two Python threads call certify 300 times each on one Certifier (the GIL is released
    inside): the calls are serialised, nothing crashes, and independent rows give what a
    Certifier of their own gives. In a subprocess, so that a crash is a failure, not the end of
    the test run."""
    done = subprocess.run([sys.executable, "-c", TWO_THREADS, QUICK_CONFIG, mode, "mpc.threads=2"],
                          capture_output=True, text=True, timeout=120, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
    assert done.returncode == 0, f"exit code {done.returncode}:\n{done.stdout}\n{done.stderr}"
    assert done.stdout.split() == ["ok", "600"]
