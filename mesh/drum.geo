// drum.geo -- transverse plane of a rotating drum as a one-cell-thick O-grid.
//
// A curved-square core (Nc x Nc quadrilaterals) and four ring blocks
// (Nc around x Nr across) between the core and the wall; every block is
// transfinite and recombined, so the mesh has quadrilaterals only and, once
// extruded by one layer, hexahedra only.
//
// Parameters (override with gmsh -setnumber NAME VALUE):
//   R          drum radius [m]
//   Nc         cells along each side of the core (4 Nc cells around the wall)
//   Nr         cells across the ring, core to wall
//   coreRatio  distance of a core corner from the axis, as a fraction of R
//   ringProgression  ratio of neighbouring ring cells, core to wall (1 = uniform)
//   dz         thickness of the single cell layer [m]
//
// Physical groups: wall (the drum), front and back (the two planes, set to
// empty by mesh/drum_mesh.py after gmshToFoam), internal (the volume).

DefineConstant[
  R = {0.2, Name "R"},
  Nc = {44, Name "Nc"},
  Nr = {20, Name "Nr"},
  coreRatio = {0.55, Name "coreRatio"},
  ringProgression = {1.0, Name "ringProgression"},
  dz = {0.01, Name "dz"}
];

a = coreRatio*R/Sqrt(2);   // half-width of the core square
// The core sides are arcs centred a distance R beyond the opposite side, so
// they bulge outwards a little and the corner cells are not too skewed.
c = R;

Point(1) = {0, 0, 0};
// core corners
Point(2) = { a, -a, 0};
Point(3) = { a,  a, 0};
Point(4) = {-a,  a, 0};
Point(5) = {-a, -a, 0};
// wall points on the diagonals
Point(6) = { R/Sqrt(2), -R/Sqrt(2), 0};
Point(7) = { R/Sqrt(2),  R/Sqrt(2), 0};
Point(8) = {-R/Sqrt(2),  R/Sqrt(2), 0};
Point(9) = {-R/Sqrt(2), -R/Sqrt(2), 0};
// centres of the core-side arcs
Point(10) = {-c, 0, 0};
Point(11) = {0, -c, 0};
Point(12) = { c, 0, 0};
Point(13) = {0,  c, 0};

// core sides (east, north, west, south)
Circle(1) = {2, 10, 3};
Circle(2) = {3, 11, 4};
Circle(3) = {4, 12, 5};
Circle(4) = {5, 13, 2};
// wall arcs
Circle(5) = {6, 1, 7};
Circle(6) = {7, 1, 8};
Circle(7) = {8, 1, 9};
Circle(8) = {9, 1, 6};
// spokes, core corner to wall
Line(9)  = {2, 6};
Line(10) = {3, 7};
Line(11) = {4, 8};
Line(12) = {5, 9};

Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Curve Loop(2) = {9, 5, -10, -1};
Plane Surface(2) = {2};
Curve Loop(3) = {10, 6, -11, -2};
Plane Surface(3) = {3};
Curve Loop(4) = {11, 7, -12, -3};
Plane Surface(4) = {4};
Curve Loop(5) = {12, 8, -9, -4};
Plane Surface(5) = {5};

Transfinite Curve{1, 2, 3, 4, 5, 6, 7, 8} = Nc + 1;
// ringProgression > 1 makes the ring cells grow from the core towards the
// wall, < 1 makes them shrink (finer near the wall).
Transfinite Curve{9, 10, 11, 12} = Nr + 1 Using Progression ringProgression;
Transfinite Surface{1} = {2, 3, 4, 5};
Transfinite Surface{2} = {2, 6, 7, 3};
Transfinite Surface{3} = {3, 7, 8, 4};
Transfinite Surface{4} = {4, 8, 9, 5};
Transfinite Surface{5} = {5, 9, 6, 2};
Recombine Surface{1, 2, 3, 4, 5};

out[] = Extrude {0, 0, dz} {
  Surface{1, 2, 3, 4, 5}; Layers{1}; Recombine;
};
// Extrude returns, per surface: top, volume, then the lateral surfaces in
// the order of the surface's curve loop. The wall arcs are the second curve
// of the loops of surfaces 2-5.
Physical Surface("back") = {1, 2, 3, 4, 5};
Physical Surface("front") = {out[0], out[6], out[12], out[18], out[24]};
Physical Surface("wall") = {out[6+3], out[12+3], out[18+3], out[24+3]};
Physical Volume("internal") = {out[1], out[7], out[13], out[19], out[25]};
