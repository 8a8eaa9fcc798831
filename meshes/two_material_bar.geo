// A 1 m x 0.1 m x 0.1 m bar made of two halves (physical volumes 1 and 2,
// i.e. material ids 1 and 2), meshed with hexahedra (Transfinite +
// Recombine) because p4est holds quadrilaterals/hexahedra only.
// Physical surfaces: 1 = end at x = 0, 2 = end at x = 1.
// Regenerate the .msh with:  gmsh -3 -format msh2 two_material_bar.geo
L = 1.0; H = 0.1; W = 0.1;
n_half = 6; n_cross = 2;

Point(1) = {0, 0, 0}; Point(2) = {L/2, 0, 0}; Point(3) = {L, 0, 0};
Point(4) = {0, H, 0}; Point(5) = {L/2, H, 0}; Point(6) = {L, H, 0};
Line(1) = {1, 2}; Line(2) = {2, 3};
Line(3) = {4, 5}; Line(4) = {5, 6};
Line(5) = {1, 4}; Line(6) = {2, 5}; Line(7) = {3, 6};
Curve Loop(1) = {1, 6, -3, -5}; Plane Surface(1) = {1};
Curve Loop(2) = {2, 7, -4, -6}; Plane Surface(2) = {2};

Transfinite Curve{1, 2, 3, 4} = n_half + 1;
Transfinite Curve{5, 6, 7} = n_cross + 1;
Transfinite Surface{1, 2};
Recombine Surface{1, 2};

out1[] = Extrude {0, 0, W} { Surface{1}; Layers{n_cross}; Recombine; };
out2[] = Extrude {0, 0, W} { Surface{2}; Layers{n_cross}; Recombine; };

Physical Volume(1) = {out1[1]};
Physical Volume(2) = {out2[1]};
// The faces at x = 0 and x = L among the extruded sides.
Physical Surface(1) = {out1[5]};
Physical Surface(2) = {out2[3]};
