"""Decks from finite-element models: the FE-deck description, its reduction, a prismatic girder mesh.

* :class:`FEDeckSpec`, :class:`FELane` (:mod:`.spec`): nodes, mass and stiffness matrices, bearing node
  sets, lanes; ABAQUS input through :func:`vbi_exudyn.engine.fe_deck.read_abaqus` (Exudyn's FEMinterface).
* :func:`reduce_deck`, :class:`ReducedDeck` (:mod:`.reduction`): Craig-Bampton or free-free + static modes.
* :func:`prismatic_girder` (:mod:`.girder`): an Euler-Bernoulli girder in the FE-deck layout.

The Exudyn deck items (``ObjectFFRFreducedOrder`` or a modal ``ObjectGenericODE2``) are built in
:mod:`vbi_exudyn.engine.fe_deck`.
"""
from .reduction import ReducedDeck, reduce_deck  # noqa: F401
from .spec import FEDeckSpec, FELane  # noqa: F401
from .girder import prismatic_girder  # noqa: F401

__all__ = ["FEDeckSpec", "FELane", "ReducedDeck", "reduce_deck", "prismatic_girder"]
