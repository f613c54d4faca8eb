"""Progress of long calls, as Python users see it.

The extension calls a Reporter (at most every 0.1 s and at the end of each
stage) with (label, done, total, unit, finished). With tqdm importable each
stage is a tqdm bar (tqdm.auto: a widget in Jupyter, text elsewhere); without
it, one record per second on the logger "ptv" at level INFO (shown after
``logging.basicConfig(level=logging.INFO)``).
"""
import logging
import time

try:
    from tqdm.auto import tqdm as _tqdm
except ImportError:  # pragma: no cover - depends on the environment
    _tqdm = None

log = logging.getLogger("ptv")


class Reporter:
    """One call's progress; close() ends any open bar."""

    def __init__(self, use_tqdm=None):
        self._tqdm = _tqdm if use_tqdm is None or use_tqdm else None
        self._bars = {}
        self._logged = {}

    def __call__(self, label, done, total, unit, finished):
        if self._tqdm is not None:
            self._bar(label, done, total, unit, finished)
        else:
            self._log(label, done, total, unit, finished)

    def _bar(self, label, done, total, unit, finished):
        bar = self._bars.get(label)
        if bar is None:
            bar = self._bars[label] = self._tqdm(total=total if total > 0 else None, desc=label, unit=" " + unit)
        bar.update(done - bar.n)
        if finished:
            bar.close()
            del self._bars[label]

    def _log(self, label, done, total, unit, finished):
        now = time.monotonic()
        if not finished and now - self._logged.get(label, -1e9) < 1.0:
            return
        self._logged[label] = now
        if total > 0:
            log.info("%s: %d/%d %s (%.0f%%)%s", label, done, total, unit, 100.0 * done / total,
                     " done" if finished else "")
        else:
            log.info("%s: %d %s%s", label, done, unit, " done" if finished else "")

    def close(self):
        for bar in self._bars.values():
            bar.close()
        self._bars.clear()
