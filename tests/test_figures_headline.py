"""sacr2.figures.headline: the README's headline table from summary tables written by hand here,
each row's text worked out by hand from them; and the committed README against the committed tables."""
import csv
from pathlib import Path

import pytest

pytest.importorskip("pandas", reason="needs the figures extra")

from sacr2.figures.headline import BEGIN, END, main  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

SUMMARY = ["variant", "n_seeds", "n_solved", "steps_to_90_mean", "steps_to_90_se", "final_success_mean",
           "final_success_se", "final_length_mean", "final_length_se", "final_success_length_mean",
           "final_success_length_se"]
AGGREGATE = ["variant", "n_seeds", "final_success_iqm", "final_success_ci_low", "final_success_ci_high",
             "auc_iqm", "auc_ci_low", "auc_ci_high"]


def write_tables(d: Path, name: str, summary: list, aggregate: list) -> None:
    for stem, cols, rows in (("summary", SUMMARY, summary), ("aggregate", AGGREGATE, aggregate)):
        with open(d / f"{name}_{stem}.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            w.writerows(rows)


@pytest.fixture
def results(tmp_path: Path) -> Path:
    d = tmp_path / "results"
    d.mkdir()
    # a variant with a comma in its name, as the real tables have ("SACR2*, b = 5"); solved by all,
    # by one, and by no seed: the three forms of the steps column
    write_tables(d, "exp",
                 [["SAC+Demo, x", 4, 4, 70400.0, 2460.0, 0.99, 0.0, 8.66, 0.42, 7.24, 0.2],
                  ["one", 2, 1, 251700.0, "", 0.5, 0.1249, 52.24, 11.8, 12.5, 3.3],
                  ["none", 3, 0, "", "", 0.58, 0.1, 53.7, 7.4, 14.1, 1.4]],
                 [["SAC+Demo, x", 4, 0.99, 0.98, 1.0, 0.781, 0.74, 0.8],
                  ["one", 2, 0.5, 0.25, 0.75, 0.17, 0.08, 0.25],
                  ["none", 3, 0.66, 0.3, 0.72, 0.16, 0.09, 0.18]])
    (d / "headline.yaml").write_text(
        "rows:\n"
        "  - {label: all, demos: default, table: exp, variant: 'SAC+Demo, x'}\n"
        "  - {label: one seed, demos: fast, table: exp, variant: one}\n"
        "  - {label: no seed, demos: none, table: exp, variant: none}\n")
    return d


# worked out by hand from the rows above: steps in thousands to 0.1k, rates to 0.01, lengths to 0.1
EXPECTED = [
    "| all | default | 4 | 70.4k ± 2.5k (4/4) | 0.99 ± 0.00 | 0.99 [0.98, 1.00] | 0.78 [0.74, 0.80] "
    "| 8.7 ± 0.4 | 7.2 ± 0.2 |",
    "| one seed | fast | 2 | 251.7k (1/2) | 0.50 ± 0.12 | 0.50 [0.25, 0.75] | 0.17 [0.08, 0.25] "
    "| 52.2 ± 11.8 | 12.5 ± 3.3 |",
    "| no seed | none | 3 | — (0/3) | 0.58 ± 0.10 | 0.66 [0.30, 0.72] | 0.16 [0.09, 0.18] "
    "| 53.7 ± 7.4 | 14.1 ± 1.4 |",
]


def readme_with(table: str) -> str:
    return f"# A README\n\nBefore the table.\n\n{BEGIN}\n\n{table}\n\n{END}\n\nAfter the table, *kept*.\n"


def run(results: Path, readme: Path, *flags: str) -> int:
    return main(["--spec", str(results / "headline.yaml"), "--readme", str(readme), *flags])


def test_rows_from_the_tables(results: Path, tmp_path: Path, capsys) -> None:
    assert run(results, tmp_path / "unused.md") == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("| variant | demos | seeds | env steps to 90% (solved) |")
    assert lines[2:] == EXPECTED


def test_write_replaces_only_the_block_and_check_sees_staleness(results: Path, tmp_path: Path) -> None:
    readme = tmp_path / "README.md"
    readme.write_text(readme_with("| an old | table |"))
    readme.chmod(0o644)
    assert run(results, readme, "--check") == 1           # the old table is stale
    assert run(results, readme, "--write") == 0
    text = readme.read_text()
    assert text.startswith("# A README\n\nBefore the table.\n\n" + BEGIN + "\n\n| variant |")
    assert text.endswith("\n".join(EXPECTED) + "\n\n" + END + "\n\nAfter the table, *kept*.\n")
    assert "| an old | table |" not in text
    assert readme.stat().st_mode & 0o777 == 0o644
    assert run(results, readme, "--check") == 0
    assert run(results, readme, "--write") == 0 and readme.read_text() == text  # idempotent

    # a redrawn table makes the README stale again; --check changes nothing
    summary = results / "exp_summary.csv"
    summary.write_text(summary.read_text().replace("70400.0", "60400.0"))
    assert run(results, readme, "--check") == 1
    assert readme.read_text() == text


def test_bad_input_is_one_line_and_leaves_the_readme(results: Path, tmp_path: Path, capsys) -> None:
    readme = tmp_path / "README.md"
    readme.write_text("no markers here\n")
    assert run(results, readme, "--write") == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(readme) in err and "headline table" in err
    assert readme.read_text() == "no markers here\n"

    readme.write_text(readme_with("| old |"))
    (results / "headline.yaml").write_text("rows:\n  - {label: x, demos: d, table: exp, variant: missing}\n")
    assert run(results, readme, "--write") == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "exp_summary.csv" in err and "'missing'" in err and "SAC+Demo, x" in err
    assert readme.read_text() == readme_with("| old |")

    (results / "headline.yaml").write_text("rows:\n  - {label: x, table: exp, variant: one}\n")
    assert run(results, readme) == 2
    err = capsys.readouterr().err.strip()
    assert "headline.yaml" in err and "rows[0]" in err and "demos" in err

    (results / "headline.yaml").write_text("rows:\n  - {label: x, demos: d, table: nope, variant: one}\n")
    assert run(results, readme) == 2
    err = capsys.readouterr().err.strip()
    assert "nope_summary.csv" in err and "--figure nope" in err


def test_committed_results_page_matches_the_committed_tables() -> None:
    """docs/results.md's headline numbers are the records' numbers: redraw a figure and not the page, and this fails."""
    assert main(["--spec", str(ROOT / "docs/results/headline.yaml"), "--readme", str(ROOT / "docs/results.md"),
                 "--check"]) == 0
