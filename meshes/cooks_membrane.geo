// Cook's membrane: the tapered panel (0,0), (48,44), (48,60), (0,44) in mm,
// meshed with N x N quadrilaterals (Transfinite + Recombine; p4est holds
// quadrilaterals/hexahedra only). The nodes are the bilinear map of an N x N
// grid of the unit square, the same mesh as the deal.II code gallery's
// Quasi_static_Finite_strain_Compressible_Elasticity (subdivided rectangle
// 48 x 44 transformed in y).
// Physical curves = boundary ids: 1 = left edge x = 0 (clamped),
// 2 = right edge x = 48 (loaded), 3 = bottom edge, 4 = top edge.
// Physical surface 1 = material id 1 (ids start at 1 as in two_material_bar.geo).
// N elements per edge, set from the command line (default 16):
//   gmsh -2 -format msh22 -setnumber N 8 cooks_membrane.geo -o cooks_membrane_8.msh
// or, meshed by vbe at run time (parameters/cooks_membrane.prm reads this
// file), from the scene: set Mesh/Geometry numbers = N = 8.
If (!Exists(N))
  N = 16;
EndIf

Point(1) = {0, 0, 0};
Point(2) = {48, 44, 0};
Point(3) = {48, 60, 0};
Point(4) = {0, 44, 0};
Line(1) = {1, 2}; // bottom
Line(2) = {2, 3}; // right
Line(3) = {3, 4}; // top
Line(4) = {4, 1}; // left
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};

Transfinite Curve{1, 2, 3, 4} = N + 1;
Transfinite Surface{1} = {1, 2, 3, 4};
Recombine Surface{1};

Physical Curve(1) = {4};
Physical Curve(2) = {2};
Physical Curve(3) = {1};
Physical Curve(4) = {3};
Physical Surface(1) = {1};
