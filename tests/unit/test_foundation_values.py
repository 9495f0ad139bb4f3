"""Pure pieces of the foundation: keys, bus configuration, restart policy, system descriptions."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from bus.config import BusConfig
from bus.errors import BusError, KeyExprError
from bus.keys import Keys
from deploy.errors import SystemFileError
from deploy.system import DEFAULT_SYSTEM, load_system, parse_system
from domain.errors import InvalidValue
from domain.restart_policy import RestartPolicy

chunks = st.text(alphabet="abcdefghijklmnopqrstuvwxyz0123456789_-.", min_size=1, max_size=10)


@given(robot=chunks, topic=st.lists(chunks, min_size=1, max_size=4).map("/".join))
def test_keys_are_hyoka_robot_topic_and_invert(robot: str, topic: str) -> None:
    keys = Keys(robot)
    key = keys.key(topic)
    assert key == f"hyoka/{robot}/{topic}"
    assert keys.relative(key) == topic


@pytest.mark.parametrize("bad", ["", "a//b", "/a", "a/", "a b", "a/*", "a/**/b", "ä"])
def test_bad_topics_are_rejected_for_publishing(bad: str) -> None:
    with pytest.raises(KeyExprError):
        Keys("talos").key(bad)


def test_wildcards_only_in_expressions_and_absolute_expressions_pass() -> None:
    keys = Keys("talos")
    assert keys.expr("sensor/**") == "hyoka/talos/sensor/**"
    assert keys.expr("hyoka/*/health/*") == "hyoka/*/health/*"
    with pytest.raises(KeyExprError):
        Keys("ta/los")


def test_bus_config_from_env_and_overrides() -> None:
    env = {"HYOKA_ZENOH_CONNECT": "tcp/127.0.0.1:1, tcp/127.0.0.1:2", "HYOKA_ROBOT": "r2", "HYOKA_ZENOH_MODE": "client"}
    config = BusConfig.from_env(env, listen=["tcp/127.0.0.1:3"], mode=None)
    assert config.connect == ("tcp/127.0.0.1:1", "tcp/127.0.0.1:2")
    assert config.robot == "r2" and config.mode == "client" and config.listen == ("tcp/127.0.0.1:3",)
    assert not config.multicast_scouting
    zconfig = config.to_zenoh()
    assert '"client"' in zconfig.get_json("mode")
    assert BusConfig.from_env(config.env()) == config
    with pytest.raises(BusError, match="mode"):
        BusConfig(mode="satellite")
    with pytest.raises(BusError, match="endpoint"):
        BusConfig(connect=("localhost",))


@given(st.integers(1, 200))
def test_backoff_grows_and_is_capped(n: int) -> None:
    policy = RestartPolicy(initial_s=0.2, factor=2.0, max_s=5.0)
    assert policy.initial_s <= policy.delay(n) <= policy.max_s
    assert policy.delay(n + 1) >= policy.delay(n)


def test_backoff_resets_after_a_stable_run() -> None:
    policy = RestartPolicy(stable_after_s=10.0)
    assert policy.next_crash_count(5, run_duration_s=0.5) == 6
    assert policy.next_crash_count(5, run_duration_s=11.0) == 1
    assert policy.delay(0) == 0.0
    with pytest.raises(InvalidValue):
        RestartPolicy(factor=0.5)


def test_default_system_file_loads() -> None:
    system = load_system(DEFAULT_SYSTEM)
    assert {a.name for a in system.actors} >= {"clock", "echo"}
    assert system.listen == ("tcp/127.0.0.1:7447",)


@pytest.mark.parametrize(
    ("data", "fragment"),
    [
        ({}, "at least one [[actor]]"),
        ({"actor": [{"name": "Bad Name", "module": "m"}]}, "must match"),
        ({"actor": [{"name": "a", "module": ""}]}, "module"),
        ({"actor": [{"name": "a", "module": "m"}, {"name": "a", "module": "n"}]}, "repeated: ['a']"),
        ({"actor": [{"name": "a", "module": "m", "params": 3}]}, "params must be a table"),
        ({"actor": [{"name": "a", "module": "m"}], "restart": {"factor": 0.1}}, "restart policy"),
    ],
)
def test_bad_system_descriptions_name_the_problem(data: dict, fragment: str) -> None:
    with pytest.raises(SystemFileError) as info:
        parse_system(data, "test.toml")
    assert "test.toml" in str(info.value) and fragment in str(info.value)


def test_missing_system_file(tmp_path) -> None:
    with pytest.raises(SystemFileError, match="does not exist"):
        load_system(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = [")
    with pytest.raises(SystemFileError, match="not valid TOML"):
        load_system(bad)
