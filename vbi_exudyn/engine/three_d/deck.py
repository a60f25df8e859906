"""Builds the 3D deck (ObjectANCFBeam chain), its moving ground nodes and the core supports.

Node coordinates of a NodePointSlope23 are (r, r_y, r_z): position and the two cross-section
vectors; the element's local x runs from -L/2 to +L/2. Measured on this element (Exudyn 1.13.6):
* interpolation is linear along the element, so 20 elements per span give the first bending
  and torsion frequencies within 0.4 % (10: 1.3 %);
* stiffness order is (EA, GA_y, GA_z, GJ, EI_y, EI_z): index 5 is vertical bending, index 1
  vertical shear;
* the mass of the r_y/r_z coordinates is lumped per global direction: inertia[1,1] + inertia[2,2]
  is the torsional inertia, inertia[0,0]/4 acts as rotary inertia of *both* bending planes, so it
  is set to 0 (no rotary inertia) and the torsional inertia is split in halves;
* the cross-section deformation coordinates are massless (singular mass matrix): Exudyn's dense
  eigenvalue routine fails; :func:`vbi_exudyn.engine.three_d.modal.modes` solves eig(M, K) instead.
A torsion (fork) restraint ties both r_y,z and r_z,y: tying only one leaves a soft
cross-section shear mode.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np

from .. import shape
from .._exu import eii, exu
from ...specs.deck import DeckSpec
from .._exu import add_object as _add

NODE_DOFS = 9
RYZ, RZY = 5, 7  # node coordinates tied by a fork support (rotation about x)


@dataclass
class BuiltDeck3D:
    nodes: List[int]
    elements: List[int]
    x_nodes: np.ndarray
    element_length: np.ndarray
    support_nodes: List[int]
    coord_index: np.ndarray = None  # global ODE2 index of coordinate 0 per node (after Assemble)

    def locate(self, x):
        """Element index and distance from the element start [m] of deck points x (clipped),
        :func:`vbi_exudyn.engine.shape.locate`."""
        return shape.locate(self.x_nodes, np.asarray(x, dtype=float))

    def weights(self, x):
        """(node indices (n, 2), linear weights (n, 2)) of deck points x
        (:func:`vbi_exudyn.engine.shape.beam3d_weights`)."""
        e, xi = self.locate(x)
        return np.stack([e, e + 1], axis=1), shape.beam3d_weights(xi / self.element_length[e])


def section(deck: DeckSpec) -> "exu.BeamSection":
    sec = exu.BeamSection()
    GA = deck.shear_stiffness
    K = np.diag([deck.EA, GA, GA, deck.GJ, deck.EI_lateral, deck.EI])
    sec.stiffnessMatrix = K
    sec.dampingMatrix = deck.stiffness_damping_coefficient * K
    sec.inertia = np.diag([0.0, 0.5 * deck.torsional_inertia, 0.5 * deck.torsional_inertia])
    sec.massPerLength = deck.mass_per_length
    return sec


def build_deck_3d(mbs, deck: DeckSpec, *, gravity: float, self_weight: bool) -> BuiltDeck3D:
    xs = [0.0]
    support_nodes = [0]
    for span in deck.spans:
        le = span / deck.elements_per_span
        for _ in range(deck.elements_per_span):
            xs.append(xs[-1] + le)
        support_nodes.append(len(xs) - 1)
    x_nodes = np.array(xs)
    x_nodes[support_nodes] = deck.support_positions
    sec = section(deck)
    nodes = [int(mbs.AddNode(eii.NodePointSlope23(referenceCoordinates=[float(x), 0, 0, 0, 1, 0, 0, 0, 1],
                                                  visualization=eii.VNodePointSlope23(show=False))))
             for x in x_nodes]
    elements = []
    for i in range(len(x_nodes) - 1):
        elements.append(_add(mbs, eii.ObjectANCFBeam, nodeNumbers=[nodes[i], nodes[i + 1]],
                             length=float(x_nodes[i + 1] - x_nodes[i]), sectionData=sec))
    if self_weight and gravity > 0:
        # consistent nodal loads of the linear elements (half an element's weight per node):
        # LoadMassProportional on an ANCFBeam's MarkerBodyMass puts the weight at the element's
        # +x end (measured: two equal spans on 3 supports gave end reactions 3/8 wL -/+ 6.7 %)
        wn = np.zeros(len(x_nodes))
        wl = deck.mass_per_length * gravity * np.diff(x_nodes)
        wn[:-1] += 0.5 * wl
        wn[1:] += 0.5 * wl
        for nd, w in zip(nodes, wn):
            mk = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=nd))
            mbs.AddLoad(eii.LoadForceVector(markerNumber=mk, loadVector=[0.0, -float(w), 0.0]))
    return BuiltDeck3D(nodes=nodes, elements=elements, x_nodes=x_nodes, element_length=np.diff(x_nodes),
                       support_nodes=support_nodes)


@dataclass
class Ground3D:
    """A ground node (fixed, or a NodePoint with prescribed x, y, z)."""

    node: int
    coord_markers: List[int]
    position_marker: int
    body: int = -1           # a body on the node for road markers (ObjectGround / the mass point)
    drives: List[int] = field(default_factory=list)  # ObjectConnectorCoordinate per direction (moving only)

    @property
    def moving(self) -> bool:
        return bool(self.drives)


def ground_keys_3d(scenario) -> List[str]:
    """Ground-node key of every support line of a 3D scenario: its group, or ``<group>@<line>``
    under wave passage (as the planar engine, :func:`vbi_exudyn.engine.ground_motion.ground_keys`)."""
    from ..ground_motion import ground_keys

    ex = scenario.excitation
    return ground_keys(scenario.ground_groups, getattr(ex, "wave_speed", None) if ex is not None else None)


def build_grounds_3d(mbs, scenario, *, fixed_node: int) -> Dict[str, Ground3D]:
    """One ground node per key of :func:`ground_keys_3d` (moving iff the scenario has an excitation;
    its x, y, z are driven by :class:`~vbi_exudyn.engine.ground_motion.GroundDriver`)."""
    moving = scenario.excitation is not None
    return {k: build_ground_3d(mbs, moving=moving, fixed_node=fixed_node) for k in sorted(set(ground_keys_3d(scenario)))}


def build_ground_3d(mbs, *, moving: bool, fixed_node: int) -> Ground3D:
    if not moving:
        return Ground3D(node=fixed_node, coord_markers=[int(mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=fixed_node, coordinate=c)))
                                                        for c in range(3)],
                        position_marker=int(mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=fixed_node))),
                        body=_add(mbs, eii.ObjectGround, referencePosition=[0.0, 0.0, 0.0]))
    n = int(mbs.AddNode(eii.NodePoint(referenceCoordinates=[0.0, 0.0, 0.0], visualization=eii.VNodePoint(show=False))))
    # the mass only keeps the node's mass matrix regular; its motion is prescribed
    body = _add(mbs, eii.ObjectMassPoint, nodeNumber=n, mass=1.0)
    cm = [int(mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=n, coordinate=c))) for c in range(3)]
    fm = [int(mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=fixed_node, coordinate=c))) for c in range(3)]
    drives = [_add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[fm[c], cm[c]]) for c in range(3)]
    return Ground3D(node=n, coord_markers=cm, position_marker=int(mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=n))),
                    body=body, drives=drives)


@dataclass
class CoreSupports:
    """The core's support lines: connectors between deck support nodes and ground nodes."""

    names: List[str]
    ground_of_line: List[Ground3D]
    connectors: Dict[str, Dict[str, int]]  # name -> direction -> connector
    constraint: Dict[str, Dict[str, bool]]


def build_core_supports(mbs, deck: DeckSpec, bd: BuiltDeck3D, grounds: Dict[str, Ground3D], fixed_node: int,
                        keys: Optional[List[str]] = None) -> CoreSupports:
    """Bearings on the deck axis at each support line (x, y, z per the specs) and a torsion fork;
    ``keys``: the ground key of every line (:func:`ground_keys_3d`; default: its group)."""
    fixed_c = [int(mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=fixed_node, coordinate=0)))]
    conns, cons, gl = {}, {}, []
    for i, (s, name) in enumerate(zip(deck.supports, deck.support_names)):
        nd = bd.nodes[bd.support_nodes[i]]
        g = grounds[keys[i] if keys is not None else s.ground]
        gl.append(g)
        dm = [int(mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=nd, coordinate=c))) for c in range(NODE_DOFS)]
        c, k = {}, {}
        # x: pinned ties, roller free, elastomeric / spring linear
        if s.kind == "pinned":
            c["x"], k["x"] = _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[g.coord_markers[0], dm[0]]), True
        elif s.kind in ("elastomeric", "spring") and s.kx > 0:
            c["x"], k["x"] = _add(mbs, eii.ObjectConnectorCoordinateSpringDamper, markerNumbers=[g.coord_markers[0], dm[0]],
                                  stiffness=s.kx, damping=s.cx), False
        # y: rigid unless ky > 0
        if s.ky > 0:
            c["y"], k["y"] = _add(mbs, eii.ObjectConnectorCoordinateSpringDamper, markerNumbers=[g.coord_markers[1], dm[1]],
                                  stiffness=s.ky, damping=s.cy), False
        else:
            c["y"], k["y"] = _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[g.coord_markers[1], dm[1]]), True
        if s.transverse_kind == "fixed":
            c["z"], k["z"] = _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[g.coord_markers[2], dm[2]]), True
        elif s.transverse_kind == "spring":
            kz, cz = s.transverse_spring
            c["z"], k["z"] = _add(mbs, eii.ObjectConnectorCoordinateSpringDamper, markerNumbers=[g.coord_markers[2], dm[2]],
                                  stiffness=kz, damping=cz), False
        # torsion fork: the ground does not rotate, so both cross-section coordinates are tied to 0
        c["fork_y"] = _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[fixed_c[0], dm[RYZ]])
        c["fork_z"] = _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[fixed_c[0], dm[RZY]])
        conns[name], cons[name] = c, k
    return CoreSupports(names=list(deck.support_names), ground_of_line=gl, connectors=conns, constraint=cons)
