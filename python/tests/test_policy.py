"""Exported policies carry a weights checksum: load_policy and the C++ loader refuse a damaged file."""

import subprocess

import numpy as np
import pytest
import torch

import ecodrive
from ecodrive.policy import weights_checksum
from conftest import QUICK_CONFIG, policy_controller, run_cli


class SmallNet(torch.nn.Module):
    """Raw-state policy with weights (a fixed seed), normalisation as a buffer."""

    def __init__(self):
        super().__init__()
        torch.manual_seed(4)
        self.register_buffer("scale", torch.tensor([20.0, 20.0, 2.0, 10.0, 10.0]))
        self.hidden = torch.nn.Linear(5, 16)
        self.out = torch.nn.Linear(16, 1)

    def forward(self, state: torch.Tensor) -> torch.Tensor:
        return 3.0 * torch.tanh(self.out(torch.relu(self.hidden(state / self.scale))))


@pytest.fixture
def saved(tmp_path):
    path = tmp_path / "small.pt"
    ecodrive.save_policy(SmallNet(), path, obs_dim=5, action_max=3.0, algorithm="test")
    return path


def flip_a_weight_bit(path, out):
    """Flips one bit in the middle of the hidden layer's weights (the zip stores them raw)."""
    weights = SmallNet().hidden.weight.detach().numpy().tobytes()
    data = bytearray(path.read_bytes())
    at = bytes(data).find(weights)
    assert at >= 0
    data[at + len(weights) // 2] ^= 0x10
    out.write_bytes(bytes(data))


def test_checksum_is_stored_and_matches(saved):
    module = ecodrive.load_policy(saved)
    assert module.weights_checksum == weights_checksum(module)
    # Independent of the loader: recomputed from the freshly built net's tensors by name.
    net = SmallNet()
    pieces = {"net." + k: v for k, v in list(net.named_parameters()) + list(net.named_buffers())}
    h = 14695981039346656037
    for name in sorted(pieces):
        for byte in name.encode() + b"\0" + pieces[name].detach().numpy().tobytes():
            h = ((h ^ byte) * 1099511628211) % 2**64
    assert module.weights_checksum == f"{h:016x}"


def test_flipped_bit_is_refused_in_python_and_cpp(saved, tmp_path, ecodrive_bin):
    damaged = tmp_path / "damaged.pt"
    flip_a_weight_bit(saved, damaged)
    assert torch.jit.load(str(damaged)) is not None  # torch alone does not notice
    with pytest.raises(ValueError, match="is damaged"):
        ecodrive.load_policy(damaged)
    args = ["simulate", QUICK_CONFIG, "--set", "world.episode_steps=5",
            "--controller", policy_controller(certified=False)]
    # The C++ loader accepts the intact file (same checksum as Python's) and refuses the damaged one.
    run_cli(ecodrive_bin, *args, "--policy", saved, "--out", tmp_path / "ok.csv")
    done = subprocess.run([ecodrive_bin, *map(str, args), "--policy", str(damaged), "--out",
                           str(tmp_path / "bad.csv")], capture_output=True, text=True)
    assert done.returncode == 2, done.stderr
    assert "is damaged" in done.stderr and str(damaged) in done.stderr
