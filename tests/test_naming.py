"""A demo script's settings (sacr2.planning.naming): read from the task config with their defaults,
an unknown key refused by name, and a file-name tag that changes with every setting but the defaults."""
from __future__ import annotations

from dataclasses import dataclass

import pytest

from sacr2.planning.naming import script_settings, settings_suffix
from tasks import peg_demo, pick_demo, stack_demo


@dataclass(frozen=True)
class Lift:
    height: float = 0.1
    steps: int = 5


def test_script_settings_fills_defaults_and_takes_the_given_keys():
    assert script_settings(Lift, {}, "grasp") == Lift()
    assert script_settings(Lift, {"grasp": None}, "grasp") == Lift()
    assert script_settings(Lift, {"grasp": {"steps": 9}}, "grasp") == Lift(0.1, 9)


def test_script_settings_names_the_unknown_key_and_the_known_ones():
    with pytest.raises(ValueError, match=r"unknown task\.insert keys \['hieght'\]; known: \['height', 'steps'\]"):
        script_settings(Lift, {"insert": {"hieght": 0.2}}, "insert")


def test_settings_suffix_is_empty_for_the_defaults_and_differs_per_setting():
    defaults = {"height": 0.1, "steps": 5}
    assert settings_suffix("_g", defaults, defaults) == ""
    a = settings_suffix("_g", {"height": 0.2, "steps": 5}, defaults)
    b = settings_suffix("_g", {"height": 0.1, "steps": 6}, defaults)
    assert a.startswith("_g") and len(a) == 2 + 8 and a != b
    # only the changed settings enter the hash: a default added later leaves the tag as it was
    assert settings_suffix("_g", {"height": 0.2, "steps": 5, "new": 1}, {**defaults, "new": 1}) == a


@pytest.mark.parametrize("script,key,tag", [(pick_demo, "grasp", "_g"), (stack_demo, "grasp", "_g"),
                                            (peg_demo, "insert", "_i")])
def test_each_task_script_names_its_default_demos_plainly_and_others_by_their_settings(script, key, tag):
    assert script.demo_name({}) == ""
    changed = script.demo_name({key: {"v_max": 0.5}})
    assert changed.startswith(tag) and changed != script.demo_name({key: {"v_max": 0.6}})
    assert script.demo_params({key: {"v_max": 0.5}})[key]["v_max"] == 0.5
    with pytest.raises(ValueError, match=rf"unknown task\.{key} keys \['speed'\]"):
        script.demo_name({key: {"speed": 1.0}})
