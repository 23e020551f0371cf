"""ecodrive.Certifier against the `ecodrive certify` CLI, row for row, and its input checks."""

import csv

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


def write_states(path, x, u, pure, ap):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x1", "x2", "u_rl"] + [f"ap_{i}" for i in range(ap.shape[1])])
        for i in range(len(x)):
            w.writerow([repr(x[i, 0]), repr(x[i, 1]), "" if pure[i] else repr(u[i])] + [repr(a) for a in ap[i]])


def cli_number(cell):
    return float(cell) if cell != "" else np.nan


@pytest.mark.parametrize("overrides", [[], ["mpc.horizon=20"]])
def test_certifier_equals_the_cli(ecodrive_bin, tmp_path, overrides):
    config = ecodrive.load_config(QUICK_CONFIG, overrides=overrides)
    certifier = ecodrive.Certifier(config)
    rng = np.random.default_rng(3)
    x, u, pure, ap = random_rows(rng, 120, certifier.horizon - 3)  # fewer predictions than N: rest are 0
    states = tmp_path / "states.csv"
    write_states(states, x, u, pure, ap)
    args = ["certify", QUICK_CONFIG, "--in", states, "--out", tmp_path / "out.csv"]
    for o in overrides:
        args += ["--set", o]
    run_cli(ecodrive_bin, *args)
    rows = read_csv(tmp_path / "out.csv")
    assert len(rows) == len(x)

    u_safe, status, info = certifier.certify(x, u, ap, pure_rmpc=pure)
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


def test_rows_are_independent_and_pure_rmpc_spellings_agree():
    certifier = ecodrive.Certifier(QUICK_CONFIG)
    x, u, pure, ap = random_rows(np.random.default_rng(5), 40, 6)
    u_s, status, _ = certifier.certify(x, u, ap, pure_rmpc=pure)
    again, _, _ = certifier.certify(x, u, ap, pure_rmpc=pure)  # no state carried over
    np.testing.assert_array_equal(u_s, again)
    order = np.random.default_rng(1).permutation(len(x))
    permuted, permuted_status, _ = certifier.certify(x[order], u[order], ap[order], pure_rmpc=pure[order])
    np.testing.assert_array_equal(permuted, u_s[order])
    np.testing.assert_array_equal(permuted_status, status[order])
    masked, _, _ = certifier.certify(x, np.ma.masked_array(u, mask=pure), ap)
    np.testing.assert_array_equal(masked, u_s)
    all_pure, _, _ = certifier.certify(x, None, ap)
    np.testing.assert_array_equal(all_pure, certifier.certify(x, u, ap, pure_rmpc=np.ones(len(x), bool))[0])
    one, one_status, _ = certifier.certify(x[0], u[0], ap[0], pure_rmpc=pure[:1])
    assert one[0] == u_s[0] and one_status[0] == status[0]


def test_stateful_certifier_keeps_each_rows_plan():
    certifier = ecodrive.Certifier(QUICK_CONFIG, num_envs=2)
    x = np.array([[1.0, 0.5], [2.0, -0.5]])
    certifier.certify(x, np.array([0.5, -0.5]))
    # A state outside the tube region: the QP is infeasible; row 0 falls back on its plan,
    # row 1 (no plan) on the brake backup of the safe formulation.
    far = np.array([[-30.0, 0.0], [-30.0, 0.0]])
    certifier.reset(1)
    _, status, info = certifier.certify(far, np.zeros(2))
    assert status[0] == "fallback_shifted_plan" and info["plan_age"][0] == 1
    assert status[1] == "backup_brake"
    with pytest.raises(ValueError, match="2 envs"):
        certifier.certify(np.zeros((3, 2)), np.zeros(3))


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
    with pytest.raises(ValueError, match="x: row 2 is not finite"):
        certifier.certify(x, np.zeros(4))
    with pytest.raises(ValueError, match="u_rl: row 1 is not finite"):
        certifier.certify(np.zeros((4, 2)), np.array([0.0, np.inf, 0.0, 0.0]))
    with pytest.raises(ValueError, match="x: expected numbers"):
        certifier.certify([["a", "b"]], [0.0])
    # A NaN action on a pure-RMPC row is not used, so it is fine.
    certifier.certify(np.zeros((2, 2)), np.array([np.nan, 0.0]), pure_rmpc=np.array([True, False]))


def test_invalid_rows_as_status():
    config = ecodrive.load_config(QUICK_CONFIG)
    certifier = ecodrive.Certifier(config)
    u_s, status, _ = certifier.certify(np.array([[1.0, 0.0], [1.0, 0.0]]), np.array([np.nan, 0.5]),
                                       on_invalid="status")
    assert status[0] == "invalid_input" and status[1] == "certified"
    assert config["mpc.u_min"] <= u_s[0] <= config["mpc.u_max"]
