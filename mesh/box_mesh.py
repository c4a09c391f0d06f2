"""A rectangular box of one cell's depth for blockMesh: the tests' boxes and the 1-D columns.

The box spans ``[0, length] x [0, height]`` in x-y, 0.01 m along z, with
``nx`` by ``ny`` cells; front and back are ``empty`` (a 2-D case). Its
floor and lid are the patch ``wall``; its sides are, by ``sides``:

- ``"wall"``: in ``wall`` too (a closed box);
- ``"symmetry"``: the patch ``sides`` of type symmetry (a column between
  mirror planes);
- ``"cyclic"``: the periodic pair ``sides`` / ``sidesRight`` (an inclined
  chute's or a shear cell's periodic column).

With ``lid=True`` the lid is a patch of its own, ``lid`` (a shear cell's
moving wall).
"""

from __future__ import annotations

#: the side faces of the hex (0 1 2 3 4 5 6 7): x = 0, x = length
_LEFT, _RIGHT = "(0 4 7 3)", "(2 6 5 1)"
_FLOOR, _LID = "(1 5 4 0)", "(3 7 6 2)"


#: the side patches of each kind of ``sides``: name -> type (the fields'
#: boundary conditions on them are of the same type)
SIDE_PATCHES = {"wall": {}, "symmetry": {"sides": "symmetry"},
                "cyclic": {"sides": "cyclic", "sidesRight": "cyclic"}}


def box_block_mesh(length: float, height: float, nx: int, ny: int, sides: str = "wall",
                   lid: bool = False) -> str:
    """The ``system/blockMeshDict`` text of the box (see the module docstring)."""
    walls = _FLOOR if lid else f"{_FLOOR} {_LID}"
    if sides == "wall":
        patches = [f"wall {{ type wall; faces ( {walls} {_LEFT} {_RIGHT} ); }}"]
    elif sides == "symmetry":
        patches = [f"wall {{ type wall; faces ( {walls} ); }}",
                   f"sides {{ type symmetry; faces ( {_LEFT} {_RIGHT} ); }}"]
    elif sides == "cyclic":
        patches = [f"wall {{ type wall; faces ( {walls} ); }}",
                   f"sides {{ type cyclic; neighbourPatch sidesRight; faces ( {_LEFT} ); }}",
                   f"sidesRight {{ type cyclic; neighbourPatch sides; faces ( {_RIGHT} ); }}"]
    else:
        raise ValueError(f"parameter 'sides' must be wall, symmetry or cyclic, got {sides!r}")
    if lid:
        patches.append(f"lid {{ type wall; faces ( {_LID} ); }}")
    body = "\n".join(f"    {p}" for p in patches)
    return f"""FoamFile {{ version 2.0; format ascii; class dictionary; object blockMeshDict; }}
scale 1;
vertices ( (0 0 0) ({length} 0 0) ({length} {height} 0) (0 {height} 0)
           (0 0 0.01) ({length} 0 0.01) ({length} {height} 0.01) (0 {height} 0.01) );
blocks ( hex (0 1 2 3 4 5 6 7) ({nx} {ny} 1) simpleGrading (1 1 1) );
boundary
(
{body}
    front {{ type empty; faces ( (4 5 6 7) ); }}
    back {{ type empty; faces ( (0 3 2 1) ); }}
);
"""
