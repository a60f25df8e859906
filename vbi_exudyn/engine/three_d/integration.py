"""Connects the 3D deck to the 3D substructure builder (piers and bearings, substructure.py).

The deck builder's side of the contract: one deck marker per bearing at (x_line, 0, z) on the
element next to the support node, the ground node of each line's group, and the calls of
``bind`` (after Assemble) and ``after_static`` (after the gravity stage) on the result.
"""
from __future__ import annotations

from typing import Dict

from .._exu import eii
from .deck import BuiltDeck3D, Ground3D
from .substructure import BearingSite, build_substructure_3d


def build_substructure_for(mbs, scenario, deck: BuiltDeck3D, grounds: Dict[str, Ground3D], hooks):
    from .deck import ground_keys_3d

    keys = ground_keys_3d(scenario)  # the ground node of every line (one per line under wave passage)
    sub = scenario.substructure
    sites, piers, ground_of = [], {}, {}
    ne = len(deck.elements)
    for i, line in enumerate(sub.lines):
        nd = deck.support_nodes[i]
        x = float(deck.x_nodes[nd])
        e = nd if nd < ne else ne - 1  # the element starting at the node (the last one ends there)
        lx = -0.5 * deck.element_length[e] if e == nd else 0.5 * deck.element_length[e]
        pier = line.name if line.pier is not None else None
        for b in line.bearings:
            m = int(mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=deck.elements[e], localPosition=[float(lx), 0.0, float(b.z)])))
            sites.append(BearingSite(name=b.name, support=b.support, x=x, z=float(b.z), deck_marker=m, pier=pier))
            ground_of[b.name] = grounds[keys[i]].node
        if pier is not None:
            piers[pier] = (line.pier, x)
            ground_of[pier] = grounds[keys[i]].node
    return build_substructure_3d(mbs, sites=sites, piers=piers, ground_node_of=lambda name: ground_of[name],
                                 deck_level=0.0, hooks=hooks, gravity=scenario.gravity)
