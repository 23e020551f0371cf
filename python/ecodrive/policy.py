"""ecodrive.load_policy: the TorchScript policy of `ecodrive export`."""


def load_policy(path):
    """Loads an exported TorchScript policy (torch.jit.load, CPU, eval mode).

    Convention: it takes RAW states, float32 [B, dim] in the world's physical units and SPEC
    order (scenario C: s_pc m, s_ch m, v_p - v_c m/s, v_c m/s, v_h m/s; B: s_pc, v_p - v_c, v_c)
    -- the observation normalisation is inside the module -- and returns the deterministic
    action u_L, float32 [B, 1] in m/s^2 within [-td3.action_max, td3.action_max]. It is the
    uncertified RL action: certify it (VecEnv(certified=True) or ecodrive.Certifier).

        policy = ecodrive.load_policy("policy.pt")
        u = policy(torch.as_tensor(obs, dtype=torch.float32))[:, 0].double().numpy()
    """
    import torch

    module = torch.jit.load(str(path), map_location="cpu")
    # torch.jit.load does not notice a flipped bit in a weight; the export stored a checksum.
    if hasattr(module, "weights_checksum"):
        actual = weights_checksum(module)
        if actual != module.weights_checksum:
            raise ValueError(f"policy '{path}' is damaged: its weights give checksum {actual}, the export "
                             f"recorded weights_checksum {module.weights_checksum}; export it again")
    module.eval()
    return module


def weights_checksum(module):
    """The `weights_checksum` attribute of an exported policy (as the C++ PolicyWeightsChecksum):
    FNV-1a 64, 16 hex digits, over the parameters and buffers sorted by dotted name, each as the
    name, a NUL byte and the tensor's raw contiguous bytes."""
    from ecodrive._core import fnv1a64

    tensors = dict(module.named_parameters())
    tensors.update(dict(module.named_buffers()))
    h = fnv1a64(b"")
    for name in sorted(tensors):
        h = fnv1a64(name.encode() + b"\0", h)
        h = fnv1a64(tensors[name].detach().cpu().contiguous().numpy().tobytes(), h)
    return f"{h:016x}"


def save_policy(net, path, obs_dim, action_max, algorithm="python", config_hash=""):
    """Exports a PyTorch policy in the `ecodrive export` format, loadable by `ecodrive simulate
    --policy`, `ecodrive evaluate --policy` and load_policy.

    net: a TorchScript-compatible module taking RAW states float32 [B, obs_dim] (the
      convention above: any normalisation inside) and returning u_L [B, 1] in m/s^2.
    The file carries the attributes the C++ loader checks (obs_dim, action_max, state_names,
    state_units, algorithm, config_hash, weights_checksum) and metadata.json, as the C++
    exporter writes them.
    """
    import json
    from typing import List

    import torch

    names = ["s_pc", "s_ch", "v_p_minus_v_c", "v_c", "v_h"]
    units = ["m", "m", "m/s", "m/s", "m/s"]
    keep = [0, 1, 2, 3, 4] if obs_dim == 5 else [0, 2, 3] if obs_dim == 3 else None
    if keep is None:
        raise ValueError(f"obs_dim: expected 5 (scenario C) or 3 (B), got {obs_dim}")

    class EcodrivePolicy(torch.nn.Module):
        obs_dim: int
        action_max: float
        state_names: List[str]
        state_units: List[str]
        algorithm: str
        config_hash: str
        weights_checksum: str

        def __init__(self):
            super().__init__()
            self.net = net
            self.obs_dim = int(obs_dim)
            self.action_max = float(action_max)
            self.state_names = [names[i] for i in keep]
            self.state_units = [units[i] for i in keep]
            self.algorithm = str(algorithm)
            self.config_hash = str(config_hash)
            self.weights_checksum = weights_checksum(self)

        def forward(self, state: torch.Tensor) -> torch.Tensor:
            return self.net(state)

    module = torch.jit.script(EcodrivePolicy().eval())
    metadata = {"format": "ecodrive_policy_v1", "obs_dim": int(obs_dim), "action_min": -float(action_max),
                "action_max": float(action_max), "action_unit": "m/s^2", "state_names": module.state_names,
                "state_units": module.state_units, "algorithm": str(algorithm), "config_hash": str(config_hash)}
    torch.jit.save(module, str(path), _extra_files={"metadata.json": json.dumps(metadata)})
    return module
