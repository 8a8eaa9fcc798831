// A quarter cylinder, radius 1 m, height 0.5 m (volume pi / 8), of
// tetrahedra (OpenCASCADE), for the curved geometry test
// (check_curved_geometry.py): 10-node tetrahedra at element order 2.
SetFactory("OpenCASCADE");
Cylinder(1) = {0, 0, 0, 0, 0, 0.5, 1, Pi / 2};
Physical Surface(1) = Surface{:};
Physical Volume(1) = {1};
