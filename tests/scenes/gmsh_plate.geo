// A 2 x 1 plate with a hole (OpenCASCADE), meshed at run time by the
// scene tests (check_gmsh_geometry.py; doc/meshes.md). Physical curves =
// boundary ids: 1 = the edge x = 0, 2 = the edge x = 2, 3 = the other
// edges and the hole. Physical surface 1 = material id 1.
SetFactory("OpenCASCADE");
Rectangle(1) = {0, 0, 0, 2, 1};
Disk(2) = {0.7, 0.5, 0, 0.2};
BooleanDifference{ Surface{1}; Delete; }{ Surface{2}; Delete; }
e = 1e-6;
left() = Curve In BoundingBox{-e, -e, -e, e, 1 + e, e};
right() = Curve In BoundingBox{2 - e, -e, -e, 2 + e, 1 + e, e};
Physical Curve(1) = {left()};
Physical Curve(2) = {right()};
Physical Curve(3) = {Curve{:}};
Physical Curve(3) -= {left(), right()};
Physical Surface(1) = {1};
