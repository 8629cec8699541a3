"""The settings' integer codes (`swarm_rl.encodings`): one definition, read by every path."""

from __future__ import annotations

import typing

import pytest

from swarm_rl import config as robot_config
from swarm_rl import encodings, registry
from swarm_rl.fixedpoint import header

SECTIONS = {
    "reward": robot_config.RewardConfig,
    "ucb": robot_config.UCBConfig,
    "council": robot_config.CouncilConfig,
    "method": robot_config.MethodConfig,
    "avoidance": robot_config.AvoidanceConfig,
}


@pytest.mark.parametrize("encoding", encodings.ENCODINGS, ids=lambda e: e.key)
def test_each_encoding_names_every_value_its_setting_takes(encoding):
    section, field = encoding.key.split(".")
    allowed = typing.get_args(SECTIONS[section].model_fields[field].annotation)
    assert sorted(encoding.names) == sorted(allowed)
    assert [encoding.code(n) for n in encoding.names] == list(range(len(encoding.names)))
    assert [encoding.name(c) for c in range(len(encoding.names))] == list(encoding.names)
    with pytest.raises(ValueError, match=encoding.key):
        encoding.code("no such value")


def test_the_c_header_defines_the_learner_settings_codes():
    text = header.generate_codes()
    for encoding in encodings.LEARNER_SETTINGS:
        for code, name in enumerate(encoding.names):
            assert f"#define SL_{encoding.prefix}_{name.upper()} {code}\n" in text
    assert header.CODES_PATH.read_text() == text


def test_each_method_declares_its_compiled_branch():
    branches = {cls.name: cls.tick_kernel for cls in registry.methods()}
    assert branches["modular"] == encodings.TICK_MODULAR
    assert branches["random"] == encodings.TICK_RANDOM
    assert branches["dynamic_window"] == encodings.TICK_DYNAMIC_WINDOW
    for name in ("r_learning", "q_learning_ct", "r_learning_algorithmic"):
        assert branches[name] is None
    taken = [b for b in branches.values() if b is not None]
    assert len(taken) == len(set(taken))
