"""sacr2.figures.agreement on hand-made run folders whose first parting row is known."""
import pandas as pd

from sacr2.figures.agreement import main, parting

EPISODES = pd.DataFrame({"episode": [1, 2, 3, 4], "env_step": [50, 100, 150, 200], "success": [0, 0, 1, 1],
                         "length": [50, 50, 50, 50]})


def write(folder, df):
    folder.mkdir()
    df.to_csv(folder / "metrics.csv", index=False)
    return folder


def test_parting_names_the_first_row_that_differs():
    other = EPISODES.copy()
    other.loc[2, "success"] = 0
    part = parting(EPISODES, other)
    assert (part.same, part.total, part.agree) == (2, 4, False)
    assert (part.row, part.changes) == (3, {"success": (1, 0)})
    assert parting(EPISODES, EPISODES.copy()).agree
    short = parting(EPISODES, EPISODES.iloc[:3])
    assert (short.same, short.total, short.row) == (3, 4, None)


def test_cli_exit_status_and_lines(tmp_path, capsys):
    a = write(tmp_path / "a", EPISODES)
    assert main([str(a), str(write(tmp_path / "same", EPISODES))]) == 0
    assert "episodes: all 4 agree" in capsys.readouterr().out
    later = EPISODES.copy()
    later.loc[3, "env_step"] = 250
    assert main([str(a), str(write(tmp_path / "b", later))]) == 1
    assert "episodes: the first 3 of 4 agree; they part at row 4 (env_step 200 vs 250)" in capsys.readouterr().out
    assert main([str(a), str(tmp_path / "missing")]) == 2


def test_machine_line_tells_the_cpus_vectors_from_the_kernels_it_ran(tmp_path, capsys):
    import yaml

    a, b = write(tmp_path / "a", EPISODES), write(tmp_path / "b", EPISODES)
    capped = {"model": "AMD EPYC", "family": 25, "model_number": 17, "isa": "AVX2",
              "flags": ["avx2", "fma", "avx512f", "avx512bw"]}
    old = {"model": "AMD EPYC", "isa": "AVX2", "flags": ["avx2", "fma"]}  # before family and model numbers
    (a / "provenance.yaml").write_text(yaml.safe_dump([{"cpu": old, "numerics": {"mode": "portable"}}]))
    (b / "provenance.yaml").write_text(yaml.safe_dump([{"cpu": capped, "numerics": {"mode": "portable"}}]))
    assert main([str(a), str(b)]) == 0
    out = capsys.readouterr().out
    assert "AMD EPYC (AVX2 CPU, ATen AVX2 kernels), numerics=portable" in out
    assert "AMD EPYC (family 25 model 17, AVX-512 CPU, ATen AVX2 kernels), numerics=portable" in out
