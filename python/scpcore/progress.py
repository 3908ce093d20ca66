"""A one-line progress bar on stderr with rate and ETA (no dependency; quiet when stderr is not a terminal
unless forced)."""

from __future__ import annotations

import sys
import time


class Progress:
    def __init__(self, total: int, unit: str, *, done: int = 0, stream=sys.stderr, width: int = 30) -> None:
        self.total, self.unit, self.done, self.stream, self.width = total, unit, done, stream, width
        self._start_done = done
        self._started = time.perf_counter()
        self._last_line = 0.0
        self._tty = hasattr(stream, "isatty") and stream.isatty()
        self.show()

    def advance(self, count: int = 1) -> None:
        self.done += count
        self.show()

    def show(self) -> None:
        elapsed = time.perf_counter() - self._started
        rate = (self.done - self._start_done) / elapsed if elapsed > 0 else 0.0
        remaining = (self.total - self.done) / rate if rate > 0 else float("nan")
        filled = int(self.width * self.done / self.total) if self.total else self.width
        eta = time.strftime("%M:%S", time.gmtime(remaining)) if remaining == remaining else "--:--"
        line = (f"[{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total} {self.unit}  "
                f"{rate:.2f} {self.unit}/s  ETA {eta}")
        now = time.perf_counter()
        if self._tty:
            self.stream.write("\r" + line)
            self.stream.flush()
        elif now - self._last_line > 10 or self.done == self.total:  # logs: a line every 10 s
            self.stream.write(line + "\n")
            self.stream.flush()
            self._last_line = now

    def close(self) -> None:
        if self._tty:
            self.stream.write("\n")
            self.stream.flush()
