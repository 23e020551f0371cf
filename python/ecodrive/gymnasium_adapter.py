"""Registers ecodrive's VecEnv with gymnasium (only imported when gymnasium is available):
gymnasium.make_vec("ecodrive/EcoDrive-v0", num_envs=E, vectorization_mode="vector_entry_point",
config=..., certified=True)."""

import gymnasium

ENV_ID = "ecodrive/EcoDrive-v0"


def make_vec_env(num_envs=1, config=None, **kwargs):
    from ecodrive.vec_env import VecEnv

    return VecEnv(config, num_envs, **kwargs)


def register():
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, vector_entry_point=make_vec_env)
