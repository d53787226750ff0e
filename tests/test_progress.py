"""Progress off a terminal: a plain line every 5% of the budget or every logger.progress_every_s,
whichever comes first, to the console and train.log; the line's fields; a real run into a pipe."""
import logging
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from sacr2.log.progress import ProgressLog, progress_bar

ROOT = Path(__file__).resolve().parents[1]
LINE = re.compile(r"updates (\d+)/(\d+) \(\d+%\), env steps (\d+), success (\d\.\d\d), "
                  r"([\d.]+) updates/s, ([\d.]+) env steps/s, ETA (\d+:\d\d:\d\d|\?)")


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def lines(caplog) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.name == "sacr2.progress"]


def make(total=1000, every_s=60.0, initial=0):
    clock, status = Clock(), {"steps": 0, "success": 0.0}
    bar = ProgressLog(total, "sac s0", lambda: (status["steps"], status["success"]), every_s=every_s,
                      initial=initial, clock=clock)
    return bar, clock, status


def test_a_line_every_five_percent_of_the_budget(caplog):
    caplog.set_level(logging.INFO, logger="sacr2.progress")
    bar, clock, status = make(total=1000)
    for _ in range(1000):
        clock.t += 0.125  # 8 updates/s (exact in binary): the budget marks come first
        status["steps"] += 2
        bar.update(1)
    bar.close()  # at the last mark already: no extra line
    got = [LINE.search(x) for x in lines(caplog)]
    assert [int(m.group(1)) for m in got] == list(range(50, 1001, 50))
    first = got[0]
    assert (first.group(2), first.group(3)) == ("1000", "100")
    assert float(first.group(5)) == pytest.approx(8.0) and float(first.group(6)) == pytest.approx(16.0)
    assert first.group(7) == "0:01:59"  # 950 updates left at 8/s
    assert got[-1].group(7) == "0:00:00"


def test_eta_leaves_out_the_first_update_which_compiles(caplog):
    caplog.set_level(logging.INFO, logger="sacr2.progress")
    bar, clock, _ = make(total=1000, every_s=600.0)
    clock.t += 120.0     # update 1 compiles for two minutes
    bar.update(1)
    for _ in range(49):  # then 10 updates/s
        clock.t += 0.1
        bar.update(1)
    (line,) = lines(caplog)
    # 950 updates left at 10/s; the mean since the start (50 in 124.9 s) would say 0:39:33
    assert LINE.search(line).group(7) == "0:01:35"


def test_a_line_every_interval_when_that_comes_first(caplog):
    caplog.set_level(logging.INFO, logger="sacr2.progress")
    bar, clock, status = make(total=100_000, every_s=60.0)
    for _ in range(300):  # 1 update/s for 5 minutes: far from 5% (5000 updates)
        clock.t += 1.0
        status["success"] = 0.25
        bar.update(1)
    got = lines(caplog)
    assert len(got) == 5
    assert "updates 60/100000" in got[0] and "success 0.25" in got[0] and "1.0 updates/s" in got[0]


def test_resumed_run_counts_from_where_it_was_and_close_says_where_it_stopped(caplog):
    caplog.set_level(logging.INFO, logger="sacr2.progress")
    bar, clock, _ = make(total=1000, initial=420)
    for _ in range(20):
        clock.t += 0.1
        bar.update(1)
    assert lines(caplog) == []  # the next mark is 450, and no 60 s passed
    bar.close()
    (line,) = lines(caplog)
    assert "updates 440/1000" in line and "10.0 updates/s" in line  # the 420 before it took no time here


def test_bar_on_a_terminal_lines_elsewhere_nothing_when_off(monkeypatch):
    from tqdm import tqdm

    status = lambda: (0, 0.0)  # noqa: E731
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False, raising=False)
    assert isinstance(progress_bar(10, "x", "auto", status=status), ProgressLog)
    off = progress_bar(10, "x", False, status=status)
    assert isinstance(off, tqdm) and off.disable
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    on = progress_bar(10, "x", "auto", status=status)
    assert isinstance(on, tqdm) and not on.disable
    on.close()


def test_a_run_into_a_pipe_logs_progress_to_the_console_and_train_log(tmp_path):
    run_dir = tmp_path / "run"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HYDRA_FULL_ERROR": "0"}
    proc = subprocess.run([sys.executable, "-m", "sacr2", "algo=sac", "budget=smoke", "budget.updates=40",
                           "logger.rollout_every=0", f"hydra.run.dir={run_dir}"],
                          cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    console = [LINE.search(x) for x in (proc.stdout + proc.stderr).splitlines() if "sacr2.progress" in x]
    logged = [LINE.search(x) for x in (run_dir / "train.log").read_text().splitlines() if "sacr2.progress" in x]
    assert all(console) and all(logged)
    # algo=sac: no pre-training, so 40 updates; a line every 2 (5%), however fast the machine
    assert [int(m.group(1)) for m in console] == [int(m.group(1)) for m in logged] == list(range(2, 41, 2))
    last = logged[-1]
    assert last.group(2) == "40" and int(last.group(3)) >= 100 and last.group(7) == "0:00:00"
    assert "\r" not in proc.stderr  # no bar's carriage returns in a log
