"""Under CI (``CI=true``, as ``.ci/run`` sets it) a skip is a failure, unless its reason is one of
the platform facts in ``tests/skips.py``: a test that cannot run in CI should say so in red."""
from __future__ import annotations

import os

import pytest

from skips import PLATFORM_SKIPS, allowed


def _in_ci() -> bool:
    return os.environ.get("CI") == "true"


def _reason(longrepr) -> str:
    # a skip's report holds (path, line, "Skipped: <reason>")
    return longrepr[2] if isinstance(longrepr, tuple) and len(longrepr) == 3 else str(longrepr)


def _fail_message(reason: str) -> str:
    return (f"skipped under CI=true: {reason.removeprefix('Skipped: ')} (CI accepts only the platform skips "
            f"of tests/skips.py: {'; '.join(PLATFORM_SKIPS)})")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if _in_ci() and report.skipped and not hasattr(report, "wasxfail"):
        reason = _reason(report.longrepr)
        if not allowed(reason):
            report.outcome = "failed"
            report.longrepr = _fail_message(reason)


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    """A module skipped whole (``pytest.importorskip`` at its top, ``allow_module_level=True``)."""
    outcome = yield
    report = outcome.get_result()
    if _in_ci() and report.skipped:
        reason = _reason(report.longrepr)
        if not allowed(reason):
            report.outcome = "failed"
            report.longrepr = _fail_message(reason)


def pytest_configure(config):
    # A module that failed this way is an error of collection; the rest of the suite still runs, so
    # that one CI run shows every such module (the exit status is non-zero all the same).
    if _in_ci():
        config.option.continue_on_collection_errors = True
