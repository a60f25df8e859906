"""The results store of a study: one file per run, a manifest, atomic writes.

Layout of ``out_dir``::

    runs/<name>.h5     stored channels, channel summary, metrics, params (only for status 'ok')
    runs/<name>.json   the run record (key, params, status, metrics, wall time, error, and the validity
                       columns valid / n_validity / validity_kinds / stopped); written last,
                       so its presence with status 'ok' is what marks a run as finished
    manifest.jsonl     every run record, one JSON object a line, rewritten atomically after each run
    table.parquet, table.csv, study.log, *.png

Only the parent process writes here (workers return their data), so a run killed mid-way leaves at
most a ``.*.part`` temp file, which never looks finished and is removed on resume.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import re
from pathlib import Path
from typing import Dict, Iterable, Mapping

import numpy as np

from ..errors import SpecError
from ..results import atomic_file, atomic_write_bytes  # noqa: F401  (the one atomic writer; re-exported)

RUNS = "runs"
MANIFEST = "manifest.jsonl"
LOCK = ".study.lock"
_SAFE = re.compile(r"[^A-Za-z0-9._=,+-]")


def run_file_stem(key: str) -> str:
    """File-system-safe stem of a run key; a hash is appended when characters had to be replaced."""
    safe = _SAFE.sub("_", key)
    if safe != key or safe.startswith("."):
        safe = safe.lstrip(".") + "-" + hashlib.sha1(key.encode()).hexdigest()[:8]
    return safe


def jsonable(value):
    """Plain JSON value: numpy scalars to Python, non-finite floats to None, other objects to str."""
    if isinstance(value, (np.generic,)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    return str(getattr(value, "name", value))


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_savefig(fig, path: Path, **kw) -> Path:
    """``fig.savefig`` through a temp file so a killed study never leaves a truncated PNG."""
    kw.setdefault("format", Path(path).suffix.lstrip(".") or "png")
    with atomic_file(path) as tmp:
        fig.savefig(tmp, **kw)
    return Path(path)


class StudyStore:
    """Files of one study directory (see the module docstring)."""

    def __init__(self, out_dir):
        self.root = Path(out_dir)
        self.runs_dir = self.root / RUNS
        self._lock_fd = None

    # ------------------------------------------------------------------ lock
    def acquire(self) -> None:
        """Create the directory and take its lock; refuse if a live process holds it."""
        self.runs_dir.mkdir(parents=True, exist_ok=True)
        lock = self.root / LOCK
        for _ in range(2):
            try:
                fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                try:
                    pid = int(lock.read_text().strip() or 0)
                except (OSError, ValueError):
                    pid = 0
                if pid and _pid_alive(pid):
                    raise SpecError("out_dir", str(self.root), f"is in use by another study (process {pid})") from None
                lock.unlink(missing_ok=True)  # left by a killed study
                continue
            os.write(fd, str(os.getpid()).encode())
            os.close(fd)
            self._lock_fd = lock
            return
        raise SpecError("out_dir", str(self.root), "could not take the study lock")

    def release(self) -> None:
        if self._lock_fd is not None:
            Path(self._lock_fd).unlink(missing_ok=True)
            self._lock_fd = None

    # ------------------------------------------------------------------ records
    def remove_stale_temp_files(self) -> int:
        n = 0
        for d in (self.root, self.runs_dir):
            for p in d.glob(".*.part*"):
                p.unlink(missing_ok=True)
                n += 1
        return n

    def read_records(self) -> Dict[str, dict]:
        """Run records found in ``runs/*.json`` (the source of truth), by key."""
        out = {}
        for p in sorted(self.runs_dir.glob("*.json")):
            try:
                rec = json.loads(p.read_text())
            except (OSError, ValueError):
                continue  # cannot happen with atomic writes; ignore rather than trust it
            if rec.get("status") == "ok" and not (self.runs_dir / rec.get("file", "")).is_file():
                continue  # the data file is gone: the run is not finished
            out[rec["key"]] = rec
        return out

    def write_run(self, record: dict, payload: dict | None) -> dict:
        """Write one run: data file first (if ok), then the record that marks it finished."""
        stem = run_file_stem(record["key"])
        rec = dict(record)
        if rec["status"] == "ok" and payload is not None:
            rec["file"] = f"{stem}.h5"
            self._write_h5(self.runs_dir / rec["file"], rec, payload)
        else:
            rec["file"] = ""
        atomic_write_text(self.runs_dir / f"{stem}.json", json.dumps(jsonable(rec), indent=1))
        return rec

    def write_manifest(self, records: Iterable[dict]) -> None:
        lines = [json.dumps(jsonable(r), sort_keys=False) for r in records]
        atomic_write_text(self.root / MANIFEST, "\n".join(lines) + ("\n" if lines else ""))

    def _write_h5(self, path: Path, rec: dict, payload: dict) -> None:
        from ..results import write_h5

        write_h5(path, time=payload["time"], channels=payload["channels"], units=payload.get("units", {}),
                 attrs={"key": rec["key"], "params": json.dumps(jsonable(rec["params"])),
                        "metrics": json.dumps(jsonable(rec["metrics"])),
                        "meta": json.dumps(jsonable(payload.get("meta", {}))),
                        "summary": json.dumps(jsonable(payload.get("summary", {}))),
                        "complete": bool(payload.get("complete", True))})


def load_run(out_dir, key: str):
    """The stored data of one run as :class:`vbi_exudyn.Results` (stored channels only).

    ``meta`` gains ``params``, ``metrics`` and ``summary`` (min/max/absmax of *all* channels).
    """
    import h5py

    from ..results import Results

    path = Path(out_dir) / RUNS / f"{run_file_stem(key)}.h5"
    if not path.is_file():
        raise SpecError("key", key, f"no stored data for this run at {path}")
    with h5py.File(path, "r") as f:
        res = Results.from_h5(f)
        res.meta.update(params=json.loads(f.attrs["params"]), metrics=json.loads(f.attrs["metrics"]),
                        summary=json.loads(f.attrs["summary"]))
        return res


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    # a zombie (killed, not yet reaped by its parent) holds no lock
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return True
