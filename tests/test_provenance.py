"""provenance.yaml: the commit and the modified source files, checked on a throw-away git repository
whose history is made here, and carried into result records."""
import subprocess
from pathlib import Path

import pytest
import yaml

from sacr2.log import provenance as P

GIT = ["git", "-c", "user.name=t", "-c", "user.email=t@t", "-c", "init.defaultBranch=main"]


def git(repo: Path, *args: str) -> str:
    return subprocess.run([*GIT, "-C", str(repo), *args], check=True, capture_output=True, text=True).stdout.strip()


@pytest.fixture()
def repo(tmp_path, monkeypatch):
    root = tmp_path / "repo"
    (root / "sacr2").mkdir(parents=True)
    (root / "docs").mkdir()
    (root / "sacr2" / "agent.py").write_text("x = 1\n")
    (root / "docs" / "notes.md").write_text("notes\n")
    git(root, "init", "-q")
    git(root, "add", ".")
    git(root, "commit", "-q", "-m", "first")
    monkeypatch.setattr(P, "ROOT", root)
    return root


def test_clean_tree_names_its_commit(repo):
    assert P.source_version() == {"commit": git(repo, "rev-parse", "HEAD"), "modified": []}


def test_only_source_changes_count_as_modified(repo):
    (repo / "docs" / "notes.md").write_text("edited\n")         # not source: the run's numbers do not depend on it
    assert P.source_version()["modified"] == []
    (repo / "sacr2" / "agent.py").write_text("x = 2\n")
    (repo / "conf").mkdir()
    (repo / "conf" / "new.yaml").write_text("a: 1\n")
    assert P.source_version()["modified"] == ["conf/", "sacr2/agent.py"]


def test_outside_a_checkout_the_commit_is_unknown(tmp_path, monkeypatch):
    monkeypatch.setattr(P, "ROOT", tmp_path)
    assert P.source_version() == {"commit": None, "modified": []}


def test_each_process_appends_an_entry(repo, tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    first = git(repo, "rev-parse", "HEAD")
    P.record_provenance(run, 0)
    (repo / "sacr2" / "agent.py").write_text("x = 3\n")
    git(repo, "commit", "-q", "-am", "second")
    P.record_provenance(run, 1500)
    entries = yaml.safe_load((run / P.PROVENANCE).read_text())
    assert [(e["commit"], e["start_update"]) for e in entries] == [(first, 0), (git(repo, "rev-parse", "HEAD"), 1500)]
    assert entries[0]["commit"] != entries[1]["commit"]


def test_records_carry_the_provenance(tmp_path):
    pytest.importorskip("pandas", reason="needs the figures extra")
    from sacr2.figures import archive_runs, load_runs
    from test_figures import write_run

    run = write_run(tmp_path / "multirun" / "0_sac_s0", ["algo=sac", "budget=smoke", "seed=0"], [0, 1, 1])
    P.record_provenance(run, 0)
    [record] = archive_runs(load_runs([run], warn=lambda _m: None), tmp_path / "records")
    assert (record / P.PROVENANCE).read_bytes() == (run / P.PROVENANCE).read_bytes()


@pytest.mark.parametrize("text", ["{not: [yaml", "commit: abc\n"])
def test_an_unreadable_file_is_kept_not_overwritten(repo, tmp_path, text):
    run = tmp_path / "run"
    run.mkdir()
    (run / P.PROVENANCE).write_text(text)
    P.record_provenance(run, 0)
    assert (run / (P.PROVENANCE + ".unreadable")).read_text() == text
    assert [e["start_update"] for e in P.read_provenance(run)] == [0]


def test_entry_names_the_cpu_and_the_isa_the_kernels_ran_on():
    import torch

    got = P.entry(0)["cpu"]
    assert got["isa"] == torch.backends.cpu.get_cpu_capability()
    with open("/proc/cpuinfo") as f:
        text = f.read()
    assert got["model"] and got["model"] in text
    first = text.split("\n\n")[0]  # the first CPU's block
    if "cpu family" in first:  # x86's; other architectures have no family number
        assert f"cpu family\t: {got['family']}\n" in first and f"\nmodel\t\t: {got['model_number']}\n" in first
    else:
        assert got["family"] is None
    flags = set(next(line for line in text.splitlines() if line.startswith("flags")).split(":", 1)[1].split())
    assert got["flags"] == [f for f in P.VECTOR_FLAGS if f in flags] and got["flags"]

