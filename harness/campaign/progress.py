"""Campaign progress: a one-line bar (runs done, runs/s, ETA, failures) redrawn on a terminal;
elsewhere (a pipe, a log file) one plain line every ``log_interval_s`` seconds and every
``log_fraction`` of the runs, so a long campaign is never silent.
"""

from __future__ import annotations

import time
from typing import TextIO


class Progress:
    """Progress of a campaign: a bar on a terminal, periodic lines otherwise.

    Parameters
    ----------
    total : int
        Runs in the campaign.
    done : int
        Runs already done before this call (resume).
    stream : file
        Where the bar goes (normally ``sys.stderr``).
    min_interval_s : float
        Least time between two redraws of the bar (s).
    log_interval_s : float
        Off a terminal: a line at least this often (s) while runs finish.
    log_fraction : float
        Off a terminal: a line each time this fraction of the runs more is done.
    label : str
        Opening word of the plain lines (``campaign``, ``reliability``, ...).
    """

    def __init__(self, total: int, done: int, stream: TextIO, min_interval_s: float = 0.2,
                 log_interval_s: float = 30.0, log_fraction: float = 0.1,
                 label: str = "campaign"):
        self.total = total
        self.label = label
        self.done = done
        self.failed = 0
        self._start_done = done
        self._stream = stream
        self._tty = bool(getattr(stream, "isatty", lambda: False)())
        self._start = time.monotonic()
        self._last = time.monotonic() if not self._tty else 0.0
        self._interval = min_interval_s
        self._log_interval = log_interval_s
        self._log_step = max(1, int(round(log_fraction * total)))
        self._next_log = done + self._log_step

    def rate_runs_per_s(self) -> float:
        """Runs per second flown in this call."""
        elapsed = time.monotonic() - self._start
        return (self.done - self._start_done) / elapsed if elapsed > 0 else 0.0

    def line(self) -> str:
        """Return the progress line text."""
        width = 30
        filled = int(width * self.done / self.total) if self.total else width
        rate = self.rate_runs_per_s()
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        eta_text = time.strftime("%H:%M:%S", time.gmtime(eta)) if eta == eta else "--:--:--"
        return (f"[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} runs "
                f"{rate:.2f} runs/s ETA {eta_text} not ok {self.failed}")

    def update(self, status: str) -> None:
        """Count one finished run with its status and redraw if due."""
        self.done += 1
        self.failed += status != "ok"
        now = time.monotonic()
        if self._tty:
            if now - self._last >= self._interval or self.done == self.total:
                self._last = now
                self._stream.write("\r" + self.line())
                self._stream.flush()
        elif self.done >= self._next_log or now - self._last >= self._log_interval:
            self._last = now
            while self._next_log <= self.done:
                self._next_log += self._log_step
            self._stream.write(f"{self.label}: {self.line_plain()}\n")
            self._stream.flush()

    def line_plain(self) -> str:
        """Return the progress as a plain line (no bar), for logs."""
        rate = self.rate_runs_per_s()
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        eta_text = time.strftime("%H:%M:%S", time.gmtime(eta)) if eta == eta else "--:--:--"
        percent = 100.0 * self.done / self.total if self.total else 100.0
        return (f"{self.done}/{self.total} runs ({percent:.0f} %), {rate:.2f} runs/s, "
                f"ETA {eta_text}, not ok {self.failed}")

    def close(self) -> None:
        """End the bar's line (terminal only)."""
        if self._tty:
            self._stream.write("\r" + self.line() + "\n")
            self._stream.flush()
