"""The dimension of a model (``DeckSpec.space``) and the spatial-only fields of the specs.

A spec field that only means something in a spatial model (lanes, torsion, track width, the
transverse ground motion ...) is "given" when it differs from its dataclass default (``None``,
``()`` or a zero). Given to a planar model it is an error naming the field; a spatial model
validates it (issue 12, /work/ONE_SPEC.md).
"""
from __future__ import annotations

import dataclasses
from typing import Iterable, List

from ..errors import SpecError

SPACES = ("planar", "spatial")
#: the reason of every "spatial-only field in a planar model" error
SPATIAL_ONLY = "spatial-only: set DeckSpec(space='spatial')"


def spatial_given(obj, names: Iterable[str]) -> List[str]:
    """Names (in the order given) of the fields of dataclass ``obj`` that differ from their default."""
    defaults = {f.name: f.default for f in dataclasses.fields(obj)}
    out = []
    for n in names:
        v, d = getattr(obj, n), defaults[n]
        if v is None and d is None:
            continue
        try:
            same = bool(v == d)
        except Exception:  # e.g. numpy arrays
            same = False
        if not same:
            out.append(n)
    return out


def reject_spatial(where: str, obj, names: Iterable[str]) -> None:
    """SpecError naming the first spatial-only field of ``obj`` that is given (a planar model)."""
    for n in spatial_given(obj, names):
        raise SpecError(f"{where}.{n}", getattr(obj, n), SPATIAL_ONLY)
