"""ecodrive.Certifier: the tube-MPC certification layer for any controller's actions."""

import numpy as np

from ecodrive import _core


class Certifier:
    """Certifies batches of actions with the tube MPC of config.mpc (SPEC section 9).

    Certifier(config, num_envs=None)
      config: an ecodrive.Config, a YAML path or None (embedded defaults).
      num_envs=None: every call certifies its rows independently from a fresh state, exactly
        as `ecodrive certify` certifies the rows of its CSV. num_envs=E: row e is env e of a
        closed loop; its last certified plan (the shifted-plan fallback) and warm start are
        kept across calls, as the VecEnv's certifier does -- reset(env) at an episode start.

    certify(x, u_rl=None, a_pred=None, pure_rmpc=None, on_invalid="raise", v_c=None) -> (u_safe, status, info)
      x: [B, 2] measured car-following states [x1 m, x2 m/s] (a single [2] state is one row).
      u_rl: [B] actions u_L in m/s^2 to certify, or None: the pure RMPC for every row. A
        numpy masked array, or pure_rmpc (a [B] bool mask), asks for the pure RMPC on the
        masked rows.
      a_pred: [B, M] predicted PV accelerations a_p(0..M-1 | k) in m/s^2, M <= horizon
        (missing entries are 0, as missing ap_ columns of the CLI); None: all 0.
      v_c: [B] CAV speeds v_c in m/s (the CLI's optional v_c column; obs[:, 3] of a scenario-C
        VecEnv). Known, they enable the first-step stop row u_s >= -v_c/tau, the
        standstill-aware preview (leader speed v_c + x2), the brake backup's input and
        guarantee check, the brake-savable row and the speed-limit row, exactly as in
        `ecodrive certify`. Required (ValueError without it) when the config's formulation uses
        it: mpc.stop_aware, mpc.backup = brake, mpc.brake_savable or mpc.respect_speed_limit
        (the default formulation does); None is
        accepted only by a formulation that needs no speed (the paper's). A numpy masked
        array marks rows whose speed is unknown (an empty CLI cell): those rows are certified
        without the rows above, explicitly.
      on_invalid: "raise" -- a NaN/inf in a used input raises ValueError naming the row;
        "status" -- the row is certified as invalid input (status "invalid_input", u = K x
        clipped to U, as the C++ certifier does).
      u_safe: [B] float64, always in U. status: [B] strings as the CLI writes them
        ("certified", "fallback_shifted_plan", ...). info: dict of [B] arrays -- qp (strings),
        xbar0 [B, 2], ubar0, cost, iterations, fast_path, plan_age, solve_us, u_rl (as used;
        NaN for pure RMPC), v_c (as used; NaN where unknown), leader_outside_bounds and
        backup_guaranteed (bool, the CLI's columns), status_code / qp_code.
    """

    def __init__(self, config=None, num_envs=None):
        from ecodrive import as_config

        self.config = as_config(config)
        if num_envs is not None and (isinstance(num_envs, bool) or int(num_envs) != num_envs or num_envs < 1):
            raise ValueError(f"num_envs: expected None or an integer >= 1, got {num_envs!r}")
        self._core = _core.Certifier(self.config, None if num_envs is None else int(num_envs))
        self.horizon = self._core.horizon
        # Whether the formulation uses the CAV speed (TubeMpc::NeedsCavSpeed): certify needs v_c.
        self.needs_v_c = self._core.needs_v_c
        self.num_envs = self._core.num_envs
        self.status_names = np.array(_core.certification_status_names())
        self.qp_names = np.array(_core.qp_outcome_names())

    def reset(self, env=None):
        """Forgets the plan and warm start of row `env` (None: every row). Stateful mode only."""
        self._core.reset(env)

    def certify(self, x, u_rl=None, a_pred=None, pure_rmpc=None, on_invalid="raise", v_c=None):
        if on_invalid not in ("raise", "status"):
            raise ValueError(f"on_invalid: expected 'raise' or 'status', got {on_invalid!r}")
        x = _float_array("x", x)
        if x.ndim == 1 and x.shape == (2,):
            x = x[None, :]
        if x.ndim != 2 or x.shape[1] != 2:
            raise ValueError(f"x: expected shape (B, 2) of [x1 m, x2 m/s], got {x.shape}")
        B = x.shape[0]
        use_rl = np.ones(B, dtype=bool)
        if u_rl is None:
            u = np.zeros(B)
            use_rl[:] = False
        else:
            if isinstance(u_rl, np.ma.MaskedArray):
                use_rl &= ~np.ma.getmaskarray(u_rl).reshape(-1)
                u_rl = u_rl.filled(0.0)
            u = _float_array("u_rl", u_rl)
            if u.ndim == 2 and u.shape[1] == 1:
                u = u[:, 0]
            if u.ndim == 0 and B == 1:
                u = u.reshape(1)
            if u.shape != (B,):
                raise ValueError(f"u_rl: expected shape ({B},) (one action per row of x, m/s^2), got {u.shape}")
        if pure_rmpc is not None:
            mask = np.asarray(pure_rmpc)
            if mask.dtype != bool or mask.shape != (B,):
                raise ValueError(f"pure_rmpc: expected a bool mask of shape ({B},), got {mask.dtype} {mask.shape}")
            use_rl &= ~mask
        if a_pred is None:
            ap = np.zeros((B, 0))
        else:
            ap = _float_array("a_pred", a_pred)
            if ap.ndim == 1 and B == 1:
                ap = ap[None, :]
            if ap.ndim != 2 or ap.shape[0] != B:
                raise ValueError(f"a_pred: expected shape ({B}, M) with M <= {self.horizon}, got {ap.shape}")
            if ap.shape[1] > self.horizon:
                raise ValueError(f"a_pred: {ap.shape[1]} predictions per row, more than the horizon "
                                 f"N = {self.horizon}")
        has_vc = np.zeros(B, dtype=bool)
        vc = np.zeros(B)
        if v_c is None and self.needs_v_c:
            keys = ("stop_aware", "backup", "brake_savable", "respect_speed_limit")
            used = ", ".join(f"mpc.{k} = {self.config[f'mpc.{k}']}" for k in keys)
            raise ValueError(f"v_c: this config's formulation needs the CAV speed of every row ({used}); "
                             f"pass v_c=[B] speeds in m/s (obs[:, 3] of a scenario-C "
                             f"VecEnv), or a numpy masked array to mark rows whose speed is unknown")
        if v_c is not None:
            has_vc[:] = True
            if isinstance(v_c, np.ma.MaskedArray):
                has_vc &= ~np.ma.getmaskarray(v_c).reshape(-1)
                v_c = v_c.filled(0.0)
            vc = _float_array("v_c", v_c)
            if vc.ndim == 0 and B == 1:
                vc = vc.reshape(1)
            if vc.shape != (B,):
                raise ValueError(f"v_c: expected shape ({B},) (the CAV speed of each row of x, m/s), got {vc.shape}")
        if on_invalid == "raise":
            _check_finite("x", x)
            _check_finite("u_rl", np.where(use_rl, u, 0.0))
            _check_finite("a_pred", ap)
            _check_finite("v_c", np.where(has_vc, vc, 0.0))
        out = self._core.certify(np.ascontiguousarray(x), np.ascontiguousarray(u), use_rl,
                                 np.ascontiguousarray(ap), np.ascontiguousarray(vc), has_vc)
        status = self.status_names[out["status"]]
        info = dict(out)
        info["status_code"] = info.pop("status")
        info["qp_code"] = info["qp"]
        info["qp"] = self.qp_names[info["qp_code"]]
        info["v_c"] = np.where(has_vc, vc, np.nan)
        return info.pop("u_safe"), status, info


def _float_array(name, value):
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: expected numbers, got {type(value).__name__} ({e})") from None


def _check_finite(name, a):
    bad = ~np.isfinite(a)
    if bad.any():
        row = int(np.argwhere(bad)[0][0])
        raise ValueError(f"{name}: row {row} is not finite ({a[row]}); pass on_invalid='status' to certify it "
                         f"as invalid input")
