"""A progress bar on standard error, shared by the sweeps and the stability analysis."""

from __future__ import annotations

import sys
import time

__all__ = ["Progress"]


class Progress:
    """A tiny progress bar on ``stream`` (default ``sys.stderr``).

    It draws only when the stream is a terminal and ``quiet`` is false, so logs, pipes and
    notebooks stay clean.  Use as a context manager; :meth:`update` advances by ``n``.
    """

    def __init__(self, total, label="sweep", quiet=False, stream=None, width=30):
        self.total = max(int(total), 1)
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        isatty = getattr(self.stream, "isatty", lambda: False)
        self.enabled = (not quiet) and bool(isatty())
        self.width = width
        self.done = 0
        self.t0 = time.perf_counter()

    def __enter__(self):
        self._draw()
        return self

    def update(self, n=1):
        """Advance the bar by ``n`` items (capped at ``total``) and redraw it.

        Parameters
        ----------
        n : int
            Number of items (models) just finished.
        """
        self.done = min(self.done + n, self.total)
        self._draw()

    def _draw(self):
        if not self.enabled:
            return
        frac = self.done / self.total
        bar = "#" * int(round(frac * self.width))
        dt = time.perf_counter() - self.t0
        self.stream.write(
            f"\r{self.label} [{bar:<{self.width}}] {self.done}/{self.total} {dt:5.1f} s"
        )
        self.stream.flush()

    def __exit__(self, *exc):
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
        return False
