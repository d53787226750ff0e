"""The committed result records keep their place in the figures: each record under
docs/results/runs/ matches the same members of the same panels as when the snapshot
tests/data/figure_members.json was taken (records read through sacr2.config_upgrade, as the
figures read them). Records added after the snapshot are not in it and not checked here; when a
figure's members change on purpose, take the snapshot again:
``python tests/test_figures_members.py > tests/data/figure_members.json``."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import yaml

from sacr2.config_upgrade import flatten, upgrade_flat
from sacr2.figures.paper import FIGURES
from sacr2.figures.runs import CONFIG, find_run_dirs, matches

ROOT = Path(__file__).resolve().parents[1]
RECORDS = ROOT / "docs" / "results" / "runs"
SNAPSHOT = Path(__file__).with_name("data") / "figure_members.json"


def members_of_records() -> dict[str, list[str]]:
    """{record folder, relative to the repository: every "figure / panel / member" it matches}."""
    out = {}
    for run in find_run_dirs([RECORDS]):
        flat = upgrade_flat(flatten(yaml.safe_load((run / CONFIG).read_text())))
        out[str(run.relative_to(ROOT))] = [f"{f.name} / {p.title} / {m.name}" for f in FIGURES.values()
                                           for p in f.panels for m in p.members if matches(flat, m.match)]
    return out


def test_each_committed_record_matches_the_members_it_matched():
    before = json.loads(SNAPSHOT.read_text())
    now = members_of_records()
    assert set(before) <= set(now), sorted(set(before) - set(now))
    changed = {run: (want, now[run]) for run, want in before.items() if now[run] != want}
    assert not changed, changed


if __name__ == "__main__":
    json.dump(members_of_records(), sys.stdout, indent=1, sort_keys=True)
    sys.stdout.write("\n")
