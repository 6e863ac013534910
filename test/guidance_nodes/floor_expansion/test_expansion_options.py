"""Stage 2's options: every one described, defaults inside their ranges, config/floor_expansion.yaml."""
from __future__ import annotations

import dataclasses

import yaml

from guidance_nodes import paths
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.options import leaves, out_of_range


def test_every_option_is_described_and_its_default_lies_in_its_range():
    found = list(leaves(ExpansionOptions()))
    assert len(found) >= 61
    for leaf in found:
        assert leaf.description, f'{leaf.path} has no description'
        for value in (leaf.default if isinstance(leaf.default, tuple) else (leaf.default,)):
            assert not out_of_range(leaf, value), out_of_range(leaf, value)
    assert all(f.metadata['description'] for f in dataclasses.fields(ExpansionOptions))   # every group too


def test_the_config_file_holds_only_values_that_differ_from_the_defaults():
    config = yaml.safe_load((paths.config_dir() / 'floor_expansion.yaml').read_text())
    values = config['floor_expansion']['ros__parameters'] or {}
    defaults = {leaf.path: leaf.default for leaf in leaves(ExpansionOptions())}
    node_defaults = {'rig_file': '', 'pair_tolerance_s': 0.04, 'input_wait_s': 0.5}
    for name, value in values.items():
        assert name in defaults or name in node_defaults, f'{name} is no parameter of floor_expansion'
        assert value != defaults.get(name, node_defaults.get(name)), f'{name}: {value} is the default'
