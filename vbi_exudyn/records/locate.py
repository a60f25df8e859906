"""Where real strong-motion records are found: never relative to the installed package.

Resolution order (documented in the README):

1. an explicit directory (``--records DIR`` on the CLI, ``records_dir=`` in the API);
2. the environment variable ``VBI_EXUDYN_RECORDS``;
3. ``./shared/records`` or ``../shared/records`` relative to the *current working directory*
   (the layout of a development checkout; never relative to this file).

The project's own synthetic records are package data (:mod:`vbi_exudyn.records.library`) and
need none of this.
"""
from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import Optional, Union

from ..errors import SpecError

ENV_VAR = "VBI_EXUDYN_RECORDS"


def records_dir(explicit: Optional[Union[str, Path]] = None, *, required: bool = False) -> Optional[Path]:
    """The directory of real records, or ``None`` when none is configured.

    Parameters
    ----------
    explicit : str or Path, optional
        A directory given by the user; it must exist.
    required : bool
        Raise :class:`SpecError` instead of returning ``None`` when nothing is found.
    """
    if explicit is not None:
        p = Path(explicit).expanduser()
        if not p.is_dir():
            raise SpecError("records_dir", str(explicit), "is not a directory")
        return p.resolve()
    env = os.environ.get(ENV_VAR)
    if env:
        p = Path(env).expanduser()
        if not p.is_dir():
            raise SpecError(ENV_VAR, env, "is not a directory (environment variable)")
        return p.resolve()
    for cand in (Path.cwd() / "shared" / "records", Path.cwd().parent / "shared" / "records"):
        if cand.is_dir():
            return cand.resolve()
    if required:
        raise SpecError("records_dir", None,
                        f"no records directory: pass --records DIR or set {ENV_VAR}")
    return None


@contextlib.contextmanager
def use_records_dir(directory, *, field: str = "records"):
    """Within the block, real records are read from ``directory`` (checked first): it is handed to
    everything that reads them, worker processes started meanwhile included, through
    ``VBI_EXUDYN_RECORDS``, restored afterwards. ``directory=None`` changes nothing. A missing
    directory is a SpecError naming ``field`` (the CLI's ``--records``)."""
    if directory is None:
        yield None
        return
    try:
        path = records_dir(directory)
    except SpecError as e:
        raise SpecError(field, directory, str(e).split(": ", 1)[-1] + "; give the directory of the real "
                        "record files") from None
    old = os.environ.get(ENV_VAR)
    os.environ[ENV_VAR] = str(path)
    try:
        yield path
    finally:
        if old is None:
            os.environ.pop(ENV_VAR, None)
        else:
            os.environ[ENV_VAR] = old
