// A tetrahedral box for tests/scenes/check_bad_input.py (case tetrahedral_mesh):
// gmsh -3 tetrahedral_box.geo -o tetrahedral_box.msh -format msh22
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 0.2, 0.2};
Physical Volume(0) = {1};
Physical Surface(0) = {1};
Physical Surface(1) = {2};
Mesh.CharacteristicLengthMax = 0.1;
