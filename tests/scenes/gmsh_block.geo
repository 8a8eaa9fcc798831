// A 1 x 0.5 x 0.3 block with a cylindrical hole through it (OpenCASCADE),
// meshed at run time by the scene tests (check_gmsh_geometry.py,
// check_bad_input.py; doc/meshes.md). Physical surfaces = boundary ids:
// 1 = the face x = 0, 2 = the face x = 1, 3 = the other faces and the
// hole. Physical volume 1 = material id 1.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 0.5, 0.3};
Cylinder(2) = {0.5, 0.25, -0.1, 0, 0, 0.5, 0.1};
BooleanDifference{ Volume{1}; Delete; }{ Volume{2}; Delete; }
e = 1e-6;
left() = Surface In BoundingBox{-e, -e, -e, e, 0.5 + e, 0.3 + e};
right() = Surface In BoundingBox{1 - e, -e, -e, 1 + e, 0.5 + e, 0.3 + e};
Physical Surface(1) = {left()};
Physical Surface(2) = {right()};
Physical Surface(3) = {Surface{:}};
Physical Surface(3) -= {left(), right()};
Physical Volume(1) = {1};
