"""A run's progress: on a terminal a tqdm bar with rate and ETA; elsewhere (Slurm, nohup, CI,
pipes), where a bar's carriage returns make no log, a plain line at a steady interval through
``logging``, so that it reaches the console and the run's ``train.log`` alike."""
from __future__ import annotations

import logging
import sys
import time
from collections.abc import Callable
from datetime import timedelta

from tqdm import tqdm

log = logging.getLogger("sacr2.progress")

Status = Callable[[], tuple[int, float]]  # (env steps, rolling success rate), read when a line is due


class ProgressLog:
    """One line every ``fraction`` of ``total`` or every ``every_s`` seconds, whichever comes first.

    The interface is the part of tqdm's that the training loop uses (``update``, ``set_postfix``,
    ``close``), so the loop drives either without knowing which.
    """

    def __init__(self, total: int, desc: str, status: Status, every_s: float = 60.0, fraction: float = 0.05,
                 initial: int = 0, clock: Callable[[], float] = time.monotonic) -> None:
        self.total, self.desc, self.status, self.every_s, self.clock = total, desc, status, every_s, clock
        self.n = initial
        self.step = max(1, round(total * fraction))  # updates between two lines at most
        self._next = (initial // self.step + 1) * self.step
        self._last = (clock(), initial, status()[0])  # (time, updates, env steps)
        self._rate_from: tuple[float, int] | None = None  # (time, updates) at the end of the first update

    def update(self, n: int = 1) -> None:
        self.n += n
        if self._rate_from is None:     # the first update compiles (algo.compile): not a rate to extrapolate
            self._rate_from = (self.clock(), self.n)
        # Called once per update: the clock is read only when the budget mark is not yet reached.
        if self.n >= self._next or self.clock() - self._last[0] >= self.every_s:
            self._emit()

    def set_postfix(self, **_: object) -> None:
        """Nothing to do: a line reads the run's status itself when it is due."""

    def close(self) -> None:
        if self.n != self._last[1]:  # a run stopped between two lines still says where it stopped
            self._emit()

    def _emit(self) -> None:
        now, (env_steps, success) = self.clock(), self.status()
        log.info(self.line(now, env_steps, success))
        self._last = (now, self.n, env_steps)
        self._next = (self.n // self.step + 1) * self.step

    def line(self, now: float, env_steps: int, success: float) -> str:
        t0, n0 = self._rate_from or (now, self.n)
        t1, n1, s1 = self._last
        dt = max(now - t1, 1e-9)
        # Rates over the last interval (what the run does now); the ETA from the mean rate since
        # the first update, which a slow or fast interval moves less.
        mean_rate = (self.n - n0) / max(now - t0, 1e-9) if self.n > n0 else 0.0
        eta = (self.total - self.n) / mean_rate if mean_rate > 0 else float("inf")
        return (f"{self.desc}: updates {self.n}/{self.total} ({100 * self.n / max(self.total, 1):.0f}%), "
                f"env steps {env_steps}, success {success:.2f}, "
                f"{(self.n - n1) / dt:.1f} updates/s, {(env_steps - s1) / dt:.1f} env steps/s, ETA {_eta(eta)}")


def _eta(seconds: float) -> str:
    return "?" if seconds == float("inf") else str(timedelta(seconds=round(seconds)))


def progress_bar(total: int, desc: str, enabled: bool | str = "auto", *, status: Status | None = None,
                 every_s: float = 60.0, initial: int = 0) -> tqdm | ProgressLog:
    """``enabled``: ``auto`` a bar on a terminal and log lines elsewhere (``status`` given); true a
    bar always; false nothing."""
    if enabled == "auto" and not sys.stderr.isatty() and status is not None:
        return ProgressLog(total, desc, status, every_s=every_s, initial=initial)
    disable = (not sys.stderr.isatty()) if enabled == "auto" else not bool(enabled)
    return tqdm(total=total, desc=desc, unit="upd", dynamic_ncols=True, disable=disable,
                smoothing=0.05, mininterval=0.5, initial=initial)
