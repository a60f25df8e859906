"""The stored time histories of study runs (``runs/<stem>.npz``): one writer, one reader.

The channels matching ``patterns`` (``Results.names`` patterns) are kept every ``every_s`` seconds
[s] of the run's step (at least every step), with ``time`` [s]; channel names are stored with '|'
for '/' (npz keys are file names). Written atomically (a killed study leaves no truncated file).
"""
from __future__ import annotations

from pathlib import Path
from typing import Iterable, Optional

import numpy as np

from ..results import atomic_file


def save(res, path, patterns: Iterable[str], *, dt: float, every_s: float = 0.01) -> Path:
    """Write the histories of ``res`` (a :class:`vbi_exudyn.Results`) matching ``patterns`` to ``path``."""
    every = max(1, int(round(every_s / dt)))
    arrs = {"time": res.time[::every]}
    for pat in patterns:
        for n in res.names(pat):
            arrs[n] = res[n][::every]
    path = Path(path)
    with atomic_file(path) as tmp:
        with open(tmp, "wb") as f:  # a file object: numpy would append '.npz' to the temp name
            np.savez_compressed(f, **{k.replace("/", "|"): v for k, v in arrs.items()})
    return path


def load(path) -> Optional[dict]:
    """The histories stored at ``path`` (channel name -> array, ``time``), or None if there is none."""
    p = Path(path)
    if not p.is_file():
        return None
    with np.load(p) as z:
        return {k.replace("|", "/"): z[k] for k in z.files}
