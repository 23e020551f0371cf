"""ecodrive from Python: the certified vectorised eco-driving environment, the tube-MPC
certifier and exported policies, on numpy (and PyTorch for policies).

    import ecodrive
    config = ecodrive.load_config("configs/paper_rmpc_rl.yaml", overrides=["seed=2"])
    env = ecodrive.VecEnv(config, num_envs=64, certified=True)
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step(actions)   # actions [E] in m/s^2

    certifier = ecodrive.Certifier(config)
    u_safe, status, info = certifier.certify(x, u_rl, a_pred)      # rows independent

    policy = ecodrive.load_policy("runs/rmpc_rl_s2/policy.pt")     # raw states [B, 5] -> m/s^2 [B, 1]

    [d.name for d in ecodrive.controllers() if d.certified]       # the registered controllers

Built by the project's CMake into build/python/: PYTHONPATH=build/python /usr/bin/python3.
"""

from ecodrive._core import Config, ConfigError, load_config as _load_config
from ecodrive._core import certification_status_names, qp_outcome_names
from ecodrive._core import ControllerDescriptor, controllers, find_controller
from ecodrive.certifier import Certifier
from ecodrive.policy import load_policy, save_policy
from ecodrive.vec_env import VecEnv

__all__ = [
    "Config",
    "ConfigError",
    "load_config",
    "VecEnv",
    "Certifier",
    "load_policy",
    "save_policy",
    "certification_status_names",
    "qp_outcome_names",
    "ControllerDescriptor",
    "controllers",
    "find_controller",
]


def load_config(path=None, overrides=()):
    """Loads a YAML experiment config with the CLI's strict loader.

    path: a YAML file, or None / "" for the embedded defaults.
    overrides: "a.b.c=value" strings, as the CLI's --set (value parsed as YAML).
    Raises ecodrive.ConfigError (a ValueError) naming the file or override, the key and what
    was expected, e.g. for an unknown key or a value out of range.
    """
    if isinstance(overrides, str):
        raise TypeError("overrides: expected a list of 'key=value' strings, got one string")
    return _load_config("" if path is None else str(path), [str(o) for o in overrides])


def as_config(config):
    """An ecodrive.Config from a Config, a YAML path or None (the embedded defaults)."""
    if isinstance(config, Config):
        return config
    if config is None or isinstance(config, str) or hasattr(config, "__fspath__"):
        return load_config(config)
    raise TypeError(f"config: expected an ecodrive.Config or a YAML path, got {type(config).__name__}")


try:  # registers "ecodrive/EcoDrive-v0" when gymnasium is importable (it is not a Debian package)
    from ecodrive import gymnasium_adapter as _gymnasium_adapter

    _gymnasium_adapter.register()
except ImportError:
    pass
