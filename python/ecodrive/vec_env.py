"""ecodrive.VecEnv: E episodes of the PV -> CAV -> HDV world stepped together in C++, every
action certified by the tube MPC (certified=True), with gymnasium's VectorEnv conventions."""

import numpy as np

from ecodrive import _core
from ecodrive.spaces import Box

_MODES = {"next_step": _core.AutoresetMode.NEXT_STEP, "same_step": _core.AutoresetMode.SAME_STEP}


class VecEnv(_core.VecEnv):
    """E independent episodes, stepped (and certified) together in C++ with the GIL released.

    VecEnv(config, num_envs, seed=None, certified=True, terminate_on_collision=None,
           autoreset_mode="next_step")

    config: an ecodrive.Config (ecodrive.load_config), a YAML path, or None (embedded defaults).
    seed: seeds the leader pool and every env's random stream exactly as `seed` does for
      `ecodrive train` (None: config['seed']); env e is the trainer's env e.
    certified: every action u_L is certified by the tube MPC (train.algorithm rmpc_rl) and
      the certified u_s is applied; False applies the actions as given (the world adds only
      the stop clamp, as for the unfiltered `rl` baseline).
    terminate_on_collision: a PV-CAV collision ends the episode with
      reward.collision_penalty (default: not certified, as the trainer does).
    autoreset_mode: "next_step" (gymnasium >= 1.0's default) -- the step that ends an episode
      returns its final observation; on the next step that env's action is ignored, the env
      is reset and its reset observation is returned with reward 0 and terminated = truncated
      = False (info["reset"] marks it). "same_step" -- the ending step returns the reset
      observation at once and the final one in info["final_obs"] (the C++ trainer's loop).

    reset(seed=None, options=None) -> (obs, info)
      seed: rebuild every env as if constructed with this seed (None: continue the streams;
        the first reset uses the constructor's seed). options: {"profile_index",
        "time_headway", "gap_pc", "gap_ch"}, each a number or one per env (as
        `ecodrive simulate --case/--hdv-T` do; unset: as in training).
    step(actions) -> (obs, reward, terminated, truncated, info)
      actions: [E] (or [E, 1]) CAV accelerations in m/s^2 (NaN/inf raise ValueError).
      obs: float64 [E, dim] in physical units, SPEC order (scenario C: s_pc m, s_ch m,
        v_p - v_c m/s, v_c m/s, v_h m/s; B: s_pc, v_p - v_c, v_c). reward [E] float64,
        terminated/truncated [E] bool (truncated: world.episode_steps reached).
      info: a dict of numpy arrays of E rows, preallocated once and rewritten by every call
        (copy what you keep); env.info_fields describes each: applied u_safe / u_applied,
        status (codes into env.status_names, -1 uncertified), fallback, qp, reward terms
        r_c/r_h/r_t/r_s, powers, T_hat, collision / collision_ch / violation / tube_flag,
        x_before / x_after, and episode_* statistics where episode_done.
    """

    metadata = {"autoreset_mode": "next_step"}
    render_mode = None
    spec = None

    def __init__(self, config=None, num_envs=1, seed=None, certified=True, terminate_on_collision=None,
                 autoreset_mode="next_step"):
        from ecodrive import as_config

        config = as_config(config)
        if autoreset_mode not in _MODES:
            raise ValueError(f"autoreset_mode: expected one of {sorted(_MODES)}, got {autoreset_mode!r}")
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs: expected an integer >= 1, got {num_envs!r}")
        if seed is None:
            seed = config["seed"]
        if terminate_on_collision is None:
            terminate_on_collision = not certified
        super().__init__(config, int(num_envs), int(seed), bool(certified), bool(terminate_on_collision),
                         _MODES[autoreset_mode])
        self.config = config
        self.metadata = dict(self.metadata, autoreset_mode=_gymnasium_mode(autoreset_mode))
        self.status_names = _core.certification_status_names()
        self.qp_names = _core.qp_outcome_names()
        dim = self.observation_dim
        speeds = 2 if dim == 5 else 1  # trailing speed entries are >= 0 (stop clamp)
        low = np.array([-np.inf] * (dim - speeds) + [0.0] * speeds)
        self.single_observation_space = Box(low, np.full(dim, np.inf), (dim,), np.float64)
        self.single_action_space = Box(config["mpc.u_min"], config["mpc.u_max"], (1,), np.float64)
        self.observation_space = Box(np.tile(low, (self.num_envs, 1)), np.inf, (self.num_envs, dim), np.float64)
        self.action_space = Box(config["mpc.u_min"], config["mpc.u_max"], (self.num_envs,), np.float64)
        self.closed = False

    def statuses(self, info):
        """The certification statuses of info["status"] as strings ("" where not certified)."""
        names = np.array(self.status_names + [""])
        return names[info["status"]]  # code -1 -> ""

    def close(self):
        self.closed = True

    @property
    def unwrapped(self):
        return self

    def __repr__(self):
        return (f"ecodrive.VecEnv(num_envs={self.num_envs}, certified={self.certified}, seed={self.seed}, "
                f"scenario={self.config['world.scenario']})")


def _gymnasium_mode(name):
    try:
        from gymnasium.vector import AutoresetMode

        return AutoresetMode.NEXT_STEP if name == "next_step" else AutoresetMode.SAME_STEP
    except ImportError:
        return name
