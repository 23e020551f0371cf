"""ecodrive.load_config: the CLI's strict loader, its errors as ecodrive.ConfigError."""

import pytest

import ecodrive
from conftest import QUICK_CONFIG, run_cli


def test_resolved_config_is_what_the_cli_prints(ecodrive_bin):
    config = ecodrive.load_config(QUICK_CONFIG, overrides=["seed=11", "mpc.horizon=12"])
    cli = run_cli(ecodrive_bin, "config", QUICK_CONFIG, "--set", "seed=11", "--set", "mpc.horizon=12")
    assert config.to_yaml().strip() in cli
    assert config["seed"] == 11 and config["mpc.horizon"] == 12
    assert config["mpc"]["horizon"] == 12
    assert config["world.scenario"] == "C"
    assert config["td3.action_max"] == 3.0
    assert config.path == QUICK_CONFIG


def test_defaults_without_a_path():
    assert ecodrive.load_config()["name"] == "default"
    assert ecodrive.load_config(None)["seed"] == ecodrive.load_config("")["seed"]


def test_unknown_key_names_the_key():
    with pytest.raises(ecodrive.ConfigError, match=r"world\.bogus"):
        ecodrive.load_config(QUICK_CONFIG, overrides=["world.bogus=1"])


def test_bad_value_names_key_and_expectation():
    with pytest.raises(ValueError, match=r"mpc\.horizon"):
        ecodrive.load_config(QUICK_CONFIG, overrides=["mpc.horizon=-3"])


def test_missing_file_and_bad_arguments():
    with pytest.raises(ecodrive.ConfigError, match="no_such_config.yaml"):
        ecodrive.load_config("no_such_config.yaml")
    with pytest.raises(TypeError, match="overrides"):
        ecodrive.load_config(QUICK_CONFIG, overrides="seed=3")
    with pytest.raises(KeyError, match="world.nothing"):
        ecodrive.load_config()["world.nothing"]
