"""Progress bars with the time left, and the package's logger (shared base: imports nothing of the
package, so every subpackage may use it).

``bar(total, description)`` is a tqdm bar on stderr (elapsed, rate and time left); the command
line turns bars off with ``--quiet``. Messages go through ``logging`` under the ``striptheory``
logger (``LOGGER``); the command line sets its level (``--quiet`` warnings only, ``--verbose``
debug).
"""

from __future__ import annotations

import logging
import sys

LOGGER = logging.getLogger("striptheory")


class _NoBar:
    """The bar's interface doing nothing (progress off)."""

    n = 0

    def update(self, n=1):
        self.n += n

    def set_description_str(self, text):
        pass

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def bar(total: float, description: str = "", *, enabled: bool = True, unit: str = "it", stream=None):
    """A progress bar of ``total`` units with the time left estimated from the rate so far
    (tqdm on ``stream``, default stderr); a no-op object with the same methods when not
    ``enabled``. Returns an object with ``update(n)``, ``set_description_str(text)``, ``close()``."""
    if not enabled:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, desc=description, unit=unit, file=stream if stream is not None else sys.stderr,
                dynamic_ncols=True, leave=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar:24}| {n_fmt}/{total_fmt} "
                           "[{elapsed} elapsed, {remaining} left]")


def staged(description: str, *, enabled: bool = True, stream=None):
    """A ``callable(fraction, message)`` for work reported as fractions in [0, 1] with a message per
    stage (the equations of motion's ``progress``): a bar of 100 % whose time left is estimated
    from the stages done so far."""
    progress = bar(100, description, enabled=enabled, unit="%", stream=stream)

    def report(fraction: float, message: str) -> None:
        target = int(round(100 * min(max(fraction, 0.0), 1.0)))
        progress.set_description_str(f"{description}: {message}")
        if target > progress.n:
            progress.update(target - progress.n)
        if fraction >= 1.0:
            progress.close()

    return report
