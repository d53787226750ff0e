"""The vocabulary of config rules: a check of one value and the words an error shows for it.

A rule judges one key's value alone; relations between keys (a batch against the replay's
capacity, ...) are ``sacr2.config.validate``'s. Standard library only, so that every reader of a
config (the figures too) can use it without the training stack.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple


class Rule(NamedTuple):
    """``check(value)`` says whether a value is allowed; ``text`` says what is ("a positive integer")."""

    check: Callable[[Any], bool]
    text: str


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _sequence(v: Any) -> bool:
    return isinstance(v, Sequence) and not isinstance(v, str)


POSITIVE_INT = Rule(lambda v: _int(v) and v > 0, "a positive integer")
NON_NEGATIVE_INT = Rule(lambda v: _int(v) and v >= 0, "an integer >= 0")
NUMBER = Rule(_number, "a number")
POSITIVE = Rule(lambda v: _number(v) and v > 0, "a number > 0")
NON_NEGATIVE = Rule(lambda v: _number(v) and v >= 0, "a number >= 0")
UNIT = Rule(lambda v: _number(v) and 0 <= v <= 1, "a number in [0, 1]")
OPEN_UNIT = Rule(lambda v: _number(v) and 0 < v <= 1, "a number in (0, 1]")
BOOL = Rule(lambda v: isinstance(v, bool), "true or false")
HIDDEN = Rule(lambda v: _sequence(v) and len(v) > 0 and all(_int(h) and h > 0 for h in v),
              "a non-empty list of positive layer widths")
VECTOR3 = Rule(lambda v: _sequence(v) and len(v) == 3 and all(_number(x) for x in v), "a list of 3 numbers")


def at_least(low: int) -> Rule:
    return Rule(lambda v: _int(v) and v >= low, f"an integer >= {low}")


def one_of(*choices: Any) -> Rule:
    return Rule(lambda v: any(v is c or (v == c and type(v) is type(c)) for c in choices),
                "one of " + ", ".join(str(c).lower() if isinstance(c, bool) else str(c) for c in choices))


def or_null(rule: Rule) -> Rule:
    """``rule``, or null (the key's "not set")."""
    return Rule(lambda v: v is None or rule.check(v), f"null or {rule.text}")


def auto_or(rule: Rule) -> Rule:
    """``rule``, or ``auto`` (the run derives the value)."""
    return Rule(lambda v: v == "auto" or rule.check(v), f"'auto' or {rule.text}")


def text(what: str) -> Rule:
    """A free string: a name or an id that another part checks where it is used (``what`` says where)."""
    return Rule(lambda v: isinstance(v, str) and v != "", f"a string: {what}")


def any_value(what: str) -> Rule:
    """Any value at all, said explicitly (``what``: what the key holds), so that a key without a
    rule is an omission a test can find, never a choice."""
    return Rule(lambda v: True, what)
