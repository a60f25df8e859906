"""Named result channels with a time vector; files only when asked (written atomically)."""
from __future__ import annotations

import contextlib
import fnmatch
import json
import os
import secrets
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterator, List

import numpy as np

from .errors import SpecError


@dataclass
class Results:
    """Time histories of one simulation.

    Attributes
    ----------
    time : ndarray, shape (n,)
        [s]; ``time[0] = 0`` is the state after the static stage.
    channels : dict of str -> ndarray, shape (n,)
        Named channels such as ``deck/x=12.5/uy`` [m] or
        ``vehicle/car1/axle1/contact_force`` [N].
    units : dict of str -> str
        SI unit of each channel.
    meta : dict
        Scenario name, solver statistics, wall time, notes.
    complete : bool
        False when the solve stopped early (the arrays end where it stopped).
    """

    time: np.ndarray
    channels: Dict[str, np.ndarray]
    units: Dict[str, str] = field(default_factory=dict)
    meta: dict = field(default_factory=dict)
    complete: bool = True

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.channels[name]
        except KeyError:
            close = [n for n in self.channels if name.split("/")[0] in n][:10]
            raise KeyError(f"no channel {name!r}; e.g. {close}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.channels

    def names(self, pattern: str = "*") -> List[str]:
        """Channel names matching a glob pattern, e.g. ``'vehicle/*/axle*/contact_force'``."""
        return [n for n in self.channels if fnmatch.fnmatchcase(n, pattern)]

    def summary(self) -> Dict[str, dict]:
        """min, max and absmax (with the time of absmax) of every channel."""
        out = {}
        for n, v in self.channels.items():
            if len(v) == 0:
                continue
            i = int(np.argmax(np.abs(v)))
            out[n] = {"min": float(np.min(v)), "max": float(np.max(v)), "absmax": float(abs(v[i])),
                      "time_of_absmax": float(self.time[i]), "unit": self.units.get(n, "")}
        return out

    def deck_deflection_names(self) -> List[str]:
        """Per deck point ``deck/x=<x>/uy_rel`` (the deck's own deflection, relative to the ground under
        the first support) where it is recorded (moving ground), else ``deck/x=<x>/uy`` (fixed ground:
        the same thing). The absolute ``uy`` under an earthquake holds the ground's own motion."""
        out = []
        for n in self.names("deck/*/uy"):
            out.append(n + "_rel" if n + "_rel" in self.channels else n)
        return out

    def check_finite(self) -> None:
        """Raise ValueError naming the first channel with NaN or inf."""
        if not np.all(np.isfinite(self.time)):
            raise ValueError("results: time vector holds NaN/inf")
        for n, v in self.channels.items():
            if not np.all(np.isfinite(v)):
                i = int(np.argmax(~np.isfinite(v)))
                raise ValueError(f"results: channel {n!r} is not finite at t = {self.time[i]:.6g} s")

    def save(self, directory, *, stem: str = "results", overwrite: bool = True) -> Path:
        """Write ``<stem>.h5`` (all channels) and ``summary.json`` atomically.

        ``directory`` is created if needed. Files of an earlier save are replaced (each through a
        temp file and ``os.replace``, so a reader never sees a half-written file); with
        ``overwrite=False`` an existing ``<stem>.h5`` is refused with a :class:`SpecError`. Files are
        created with the user's umask (``0o666 & ~umask``). Nothing is written if any value is NaN
        or inf. Returns the directory.

        Raises
        ------
        SpecError
            ``directory`` is a file, lies under a file, is not writable, or (``overwrite=False``)
            already holds ``<stem>.h5``.
        """
        self.check_finite()
        d = check_output_dir(directory, field="directory")
        target = d / f"{stem}.h5"
        if target.is_dir():
            raise SpecError("stem", stem, f"{target} is a directory; choose another stem or directory")
        if target.exists() and not overwrite:
            raise SpecError("directory", str(d), f"already holds {target.name}; pass overwrite=True or "
                            "choose another directory")
        write_h5(target, time=self.time, channels=self.channels, units=self.units,
                 attrs={"complete": bool(self.complete), "meta": json.dumps(self.meta, default=str)})
        _write_json_atomic(d / "summary.json", {"complete": self.complete, "meta": self.meta,
                                                "channels": self.summary()})
        return d

    @classmethod
    def load(cls, directory, *, stem: str = "results") -> "Results":
        """Read what :meth:`save` wrote."""
        import h5py

        d = Path(directory)
        with h5py.File(d / f"{stem}.h5", "r") as f:
            return cls.from_h5(f)

    @classmethod
    def from_h5(cls, f) -> "Results":
        """Results from an open h5py file laid out as :meth:`save` writes it."""
        import h5py

        ch, units = {}, {}

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                ch[name] = obj[...]
                units[name] = str(obj.attrs.get("unit", ""))

        f["channels"].visititems(visit)
        return cls(time=f["time"][...], channels=ch, units=units, meta=json.loads(f.attrs["meta"]),
                   complete=bool(f.attrs["complete"]))


def write_h5(path, *, time, channels, units, attrs) -> None:
    """The one HDF5 writer (results and study runs): ``attrs`` on the root, ``time`` [s] and one
    dataset per channel under ``channels/`` with its ``unit`` attribute; written atomically."""
    import h5py

    with atomic_file(path) as tmp:
        with h5py.File(tmp, "w") as f:
            for k, v in attrs.items():
                f.attrs[k] = v
            f.create_dataset("time", data=time).attrs["unit"] = "s"
            g = f.create_group("channels")
            for n, v in channels.items():
                g.create_dataset(n, data=v).attrs["unit"] = units.get(n, "")


def _write_json_atomic(path: Path, obj) -> None:
    atomic_write_bytes(path, json.dumps(obj, indent=1, default=str).encode("utf-8"))


# ----------------------------------------------------------------------------- the one atomic writer
@contextlib.contextmanager
def atomic_file(path) -> Iterator[Path]:
    """Yield a temp path beside ``path``; on success it is ``os.replace``d onto ``path``.

    The temp file is created with ``os.open(..., 0o666)``, so the kernel applies the user's umask
    (``tempfile.mkstemp`` would give 0600). On any exception (also KeyboardInterrupt) the temp file
    is removed and ``path`` is left as it was. Every file the package writes (results, summaries,
    plots, study files) goes through here.
    """
    path = Path(path)
    for _ in range(100):
        tmp = path.parent / f".{path.name}.{secrets.token_hex(4)}.part"
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        break
    else:  # pragma: no cover - 100 random clashes
        raise FileExistsError(f"no free temp name beside {path}")
    os.close(fd)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def atomic_write_bytes(path, data: bytes) -> None:
    """Write ``data`` through :func:`atomic_file` (flushed and fsynced before the rename)."""
    with atomic_file(path) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())


def check_output_dir(directory, *, field: str = "--out") -> Path:
    """Create ``directory`` if needed and check that files can be written there.

    Raises :class:`SpecError` naming ``field`` when it is a file, lies under a file or is not
    writable; returns the directory as a Path.
    """
    d = Path(directory).expanduser()
    for parent in (d, *d.parents):
        if parent.exists():
            if not parent.is_dir():
                what = "is a file" if parent == d else f"lies under the file {parent}"
                raise SpecError(field, str(directory), f"{what}; give a directory")
            break
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise SpecError(field, str(directory), f"cannot be created ({e.strerror}); give a writable directory") from None
    if not os.access(d, os.W_OK | os.X_OK):
        raise SpecError(field, str(directory), "is not writable; give a writable directory")
    probe = d / f".vbi_write_test.{secrets.token_hex(4)}"
    try:  # os.access can be wrong (read-only mounts, ACLs): try a real file
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        os.remove(probe)
    except OSError as e:
        raise SpecError(field, str(directory), f"is not writable ({e.strerror}); give a writable directory") from None
    return d
