"""Under CI=true a skip fails, except for the platform facts of tests/skips.py: a small suite run
through the suite's own conftest, with and without CI, and what each of its tests ends as."""
import os
import shutil
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree

from skips import NO_TMPFS, PLATFORM_SKIPS

HERE = Path(__file__).parent

TESTS = f'''
import pytest

def test_passes():
    pass

def test_skips_for_a_missing_tool():
    pytest.skip("the tool is not installed")

def test_skips_for_a_platform_fact():
    pytest.skip({NO_TMPFS!r})

@pytest.mark.skipif(True, reason="an extra is missing")
def test_marked_skip():
    pass

@pytest.mark.skipif(True, reason={NO_TMPFS!r})
def test_marked_platform_skip():
    pass

@pytest.fixture
def needs_a_tool():
    pytest.skip("a fixture's tool is missing")

def test_skipped_by_its_fixture(needs_a_tool):
    pass

@pytest.mark.xfail(strict=True, reason="a known bug")
def test_known_bug():
    assert False
'''
MODULE_SKIP = '''
import pytest
pytest.importorskip("a_module_that_is_not_installed")

def test_never_collected():
    pass
'''


def _outcomes(tmp_path: Path, ci: bool) -> tuple[int, dict[str, str], str]:
    for name in ("conftest.py", "skips.py"):
        shutil.copy(HERE / name, tmp_path / name)
    (tmp_path / "test_small.py").write_text(TESTS)
    (tmp_path / "test_extra.py").write_text(MODULE_SKIP)
    env = {k: v for k, v in os.environ.items() if k != "CI"} | ({"CI": "true"} if ci else {})
    xml = tmp_path / "out.xml"
    proc = subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-q", f"--junitxml={xml}",
                           "--rootdir", str(tmp_path), str(tmp_path)], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)
    outcomes = {}
    for case in ElementTree.parse(xml).getroot().iter("testcase"):
        kinds = [child.tag for child in case if child.tag in ("failure", "error", "skipped")]
        outcomes[case.get("name") or case.get("classname")] = kinds[0] if kinds else "passed"
    return proc.returncode, outcomes, proc.stdout


def test_without_ci_skips_are_skips(tmp_path):
    rc, outcomes, out = _outcomes(tmp_path, ci=False)
    assert rc == 0, out
    assert outcomes == {"test_passes": "passed", "test_skips_for_a_missing_tool": "skipped",
                        "test_skips_for_a_platform_fact": "skipped", "test_marked_skip": "skipped",
                        "test_marked_platform_skip": "skipped", "test_skipped_by_its_fixture": "skipped",
                        "test_known_bug": "skipped", "test_extra": "skipped"}, out


def test_under_ci_only_platform_skips_stay_skips(tmp_path):
    rc, outcomes, out = _outcomes(tmp_path, ci=True)
    assert rc == 1, out
    assert outcomes == {"test_passes": "passed", "test_skips_for_a_missing_tool": "failure",
                        "test_skips_for_a_platform_fact": "skipped",
                        "test_marked_skip": "error",  # a skipif mark acts in the test's set-up
                        "test_marked_platform_skip": "skipped", "test_skipped_by_its_fixture": "error",
                        "test_known_bug": "skipped",  # an expected failure is not a skip
                        "test_extra": "error"}, out  # the whole module, skipped at import
    assert "skipped under CI=true: the tool is not installed" in out
    assert "skipped under CI=true: could not import 'a_module_that_is_not_installed'" in out


def test_every_platform_skip_says_why_ci_cannot_change_it():
    assert PLATFORM_SKIPS and all(reason and why for reason, why in PLATFORM_SKIPS.items())
