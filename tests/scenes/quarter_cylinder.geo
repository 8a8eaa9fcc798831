// A quarter cylinder, radius 1 m, height 0.5 m (volume pi / 8), of
// hexahedra: the quarter disc's recombined quadrilaterals extruded in two
// layers. For the curved geometry test (check_curved_geometry.py), with
// the scene's Mesh size and element order (27-node hexahedra at order 2).
Point(1) = {0, 0, 0};
Point(2) = {1, 0, 0};
Point(3) = {0, 1, 0};
Line(1) = {1, 2};
Circle(2) = {2, 1, 3};
Line(3) = {3, 1};
Curve Loop(1) = {1, 2, 3};
Plane Surface(1) = {1};
Recombine Surface{1};
out[] = Extrude {0, 0, 0.5} { Surface{1}; Layers{2}; Recombine; };
Physical Surface(1) = {1};      // z = 0
Physical Volume(1) = {out[1]};  // material id 1
