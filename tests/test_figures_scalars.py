"""sacr2.figures.scalars: scalars written by the training's own Recording into a real run.rrd,
read back with Rerun's reader, at env steps whose answers are worked out by hand."""
from pathlib import Path

import pytest

pytest.importorskip("pandas", reason="needs the figures extra")

from sacr2.figures.scalars import last_above, main, read_scalars, value_at  # noqa: E402
from sacr2.log.recording import Recording  # noqa: E402

# (env_step, update, q/mean, alpha): pre-training logs at env step 1000 (updates 250-750), then online
LOGGED = [(1000, 250, 20.0, 0.9), (1000, 500, 60.0, 0.8), (1000, 750, 104.0, 0.7),
          (2000, 1000, 130.0, 0.6), (4000, 1250, 101.0, 0.5), (6000, 1500, 80.0, 0.4)]


def make_run(tmp_path: Path, name: str, logged=LOGGED) -> Path:
    run = tmp_path / name
    (run / ".hydra").mkdir(parents=True)
    (run / ".hydra" / "config.yaml").write_text("seed: 0\n")
    (run / "metrics.csv").write_text("episode,env_step,success\n1,100,0\n")
    rec = Recording(run / "run.rrd", name)
    for env_step, update, q, alpha in logged:
        rec.scalars({"q/mean": q, "alpha": alpha}, env_step, update)
    rec.close()
    return run


def test_scalars_read_back_in_update_order(tmp_path: Path) -> None:
    s = read_scalars(make_run(tmp_path, "a") / "run.rrd", ["q/mean", "/alpha"])
    assert s["q/mean"]["update"].tolist() == [250, 500, 750, 1000, 1250, 1500]
    assert s["q/mean"]["value"].tolist() == pytest.approx([20.0, 60.0, 104.0, 130.0, 101.0, 80.0])
    assert s["/alpha"]["value"].tolist() == pytest.approx([0.9, 0.8, 0.7, 0.6, 0.5, 0.4])
    q = s["q/mean"]
    # latest-at: env step 1000 holds three logs, the last (update 750) counts; 3000 -> the 2000 log
    assert value_at(q, 1000) == pytest.approx(104.0)
    assert value_at(q, 3000) == pytest.approx(130.0)
    assert value_at(q, 999) != value_at(q, 999)          # NaN before the first log
    assert last_above(q, 100) == 4000                     # 101 at env step 4000, then 80
    assert last_above(q, 200) is None


def test_table_one_row_per_run_and_errors_name_the_file(tmp_path: Path, capsys) -> None:
    make_run(tmp_path / "runs", "a")
    make_run(tmp_path / "runs", "b", [(1000, 250, 50.0, 0.9), (3000, 500, 90.0, 0.8)])
    assert main([str(tmp_path / "runs"), "--at", "1000,5000", "--above", "100"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == "| run | q/mean at 1k | q/mean at 5k | max | last above 100 |"
    assert lines[2:] == ["| a | 104.00 | 101.00 | 130.00 | 4k |", "| b | 50.00 | 90.00 | 90.00 | never |"]

    assert main([str(tmp_path / "runs" / "a"), "--name", "q/nope"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "run.rrd" in err and "'q/nope'" in err and "q/mean" in err

    (tmp_path / "runs" / "a" / "run.rrd").unlink()        # a result record keeps no recording
    (tmp_path / "runs" / "b" / "run.rrd").unlink()
    assert main([str(tmp_path / "runs")]) == 2
    assert "no run.rrd" in capsys.readouterr().err


def test_a_result_record_keeps_the_scalars_and_reads_like_its_run(tmp_path: Path, capsys) -> None:
    from sacr2.figures import archive_runs, load_run

    run = make_run(tmp_path / "runs", "a")
    (record,) = archive_runs([load_run(run)], tmp_path / "records")
    kept = (record / "scalars.csv.xz").read_bytes()
    args = ["--at", "1000,3000,5000", "--above", "100"]
    assert main([str(run), *args]) == 0
    from_run = capsys.readouterr().out
    assert main([str(record), *args]) == 0               # no run.rrd there: its scalars.csv.xz
    assert capsys.readouterr().out == from_run
    assert "| a | 104.00 | 130.00 | 101.00 | 130.00 | 4k |" in from_run
    assert main([str(record), "--name", "alpha", "--at", "6000"]) == 0
    assert "| a | 0.40 | 0.90 |" in capsys.readouterr().out
    # archived again, from the run or from the record itself: the same bytes
    archive_runs([load_run(run)], tmp_path / "records")
    archive_runs([load_run(record)], tmp_path / "records")
    assert (record / "scalars.csv.xz").read_bytes() == kept
    (copy,) = archive_runs([load_run(record)], tmp_path / "elsewhere")
    assert (copy / "scalars.csv.xz").read_bytes() == kept

    assert main([str(record), "--name", "loss/actor"]) == 2   # not one of the kept scalars
    err = capsys.readouterr().err
    assert "scalars.csv.xz" in err and "'loss/actor'" in err and "q/mean" in err
