"""Connects the 3D deck to the 3D substructure builder (piers and bearings, substructure.py).

The deck builder's side of the contract: one deck marker per bearing at (x_line, 0, z) on the
element next to the support node, the ground node of each line's group, and the calls of
``bind`` (after Assemble) and ``after_static`` (after the gravity stage) on the result.

A spatial support line is one :class:`~vbi_exudyn.specs.deck.SupportSpec` with its
``bearing_offsets``; :func:`bearing_law` turns it into the law of each of its bearings (the
line's stiffnesses and dampings split equally, mu the same).
"""
from __future__ import annotations

from typing import Dict

from .._exu import eii
from .bearing import bearing_law
from .deck import BuiltDeck3D, Ground3D
from .substructure import BearingSite, build_substructure_3d


def build_substructure_for(mbs, scenario, deck: BuiltDeck3D, grounds: Dict[str, Ground3D], hooks):
    from .deck import ground_keys_3d

    keys = ground_keys_3d(scenario)  # the ground node of every line (one per line under wave passage)
    d = scenario.deck
    sites, piers, ground_of = [], {}, {}
    ne = len(deck.elements)
    pos = d.support_positions
    for i, (s, line) in enumerate(zip(d.supports, d.support_names)):
        nd = deck.support_nodes[i]
        x = float(deck.x_nodes[nd])
        e = nd if nd < ne else ne - 1  # the element starting at the node (the last one ends there)
        lx = -0.5 * deck.element_length[e] if e == nd else 0.5 * deck.element_length[e]
        pier = (s.pier.name or f"pier{i}") if s.pier is not None else None
        zs = s.bearing_offsets or (0.0,)
        trib = 0.5 * ((pos[i] - pos[i - 1]) if i > 0 else 0.0) + 0.5 * ((pos[i + 1] - pos[i]) if i + 1 < len(pos) else 0.0)
        # stopper default: the deck's axial stiffness EA / length, as planar (SupportSpec.k_stopper)
        law = bearing_law(s, len(zs), dead_load=d.mass_per_length * trib * scenario.gravity,
                          k_stopper=d.EA / d.length)
        for name, z in zip(s.bearing_names(line), zs):
            m = int(mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=deck.elements[e], localPosition=[float(lx), 0.0, float(z)])))
            sites.append(BearingSite(name=name, support=law, x=x, z=float(z), deck_marker=m, pier=pier))
            ground_of[name] = grounds[keys[i]].node
        if pier is not None:
            piers[pier] = (s.pier, x)
            ground_of[pier] = grounds[keys[i]].node
    return build_substructure_3d(mbs, sites=sites, piers=piers, ground_node_of=lambda name: ground_of[name],
                                 deck_level=0.0, hooks=hooks, gravity=scenario.gravity)
