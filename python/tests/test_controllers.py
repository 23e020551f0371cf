"""ecodrive.controllers() is the CLI's controller table: compared with `ecodrive controllers`
(the CSV the executable prints) and with the names `ecodrive simulate --controller` accepts."""

import csv
import io
import re

import pytest

import ecodrive
from conftest import run_cli


def test_python_table_equals_the_cli_table(ecodrive_bin):
    cli = list(csv.DictReader(io.StringIO(run_cli(ecodrive_bin, "controllers"))))
    assert cli, "ecodrive controllers printed no controller"
    py = [{"name": d.name, "certified": str(int(d.certified)), "needs_policy": str(int(d.needs_policy)),
           "default_scenario": d.default_scenario} for d in ecodrive.controllers()]
    assert py == cli


def test_python_names_are_the_ones_simulate_accepts(ecodrive_bin):
    help_text = run_cli(ecodrive_bin, "simulate", "--help")
    listed = re.search(r"CAV controller: ([^\n]*)", help_text)
    assert listed, help_text
    assert [d.name for d in ecodrive.controllers()] == [n.strip() for n in listed.group(1).split(",")]


def test_find_controller_gives_the_row_and_refuses_an_unknown_name_with_the_known_list():
    for d in ecodrive.controllers():
        found = ecodrive.find_controller(d.name)
        assert (found.name, found.certified, found.needs_policy, found.default_scenario) == \
            (d.name, d.certified, d.needs_policy, d.default_scenario)
    with pytest.raises(ecodrive.ConfigError) as e:
        ecodrive.find_controller("no_such_controller")
    for d in ecodrive.controllers():
        assert d.name in str(e.value)
