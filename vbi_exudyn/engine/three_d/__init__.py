"""3D engine: ANCF beam deck with torsion, 3D vehicles, moving tyre contacts, 3-component ground."""
